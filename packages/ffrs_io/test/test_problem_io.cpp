#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "ffrs_io/map_io.hpp"
#include "ffrs_io/problem_io.hpp"
#include "test_util.hpp"

namespace ffrs::io {
namespace {

namespace fs = std::filesystem;
using test::data_path;
using test::scratch_dir;
using test::write_file;

TEST(ProblemIo, LoadsSmallProblem) {
  std::string err;
  auto problem = load_problem(data_path("small_problem.yaml"), &err);
  ASSERT_TRUE(problem) << err;
  EXPECT_TRUE(fs::equivalent(problem->map_yaml, data_path("small_map.yaml")));
  EXPECT_TRUE(fs::equivalent(problem->queries_csv, data_path("small_queries.csv")));
  EXPECT_DOUBLE_EQ(problem->robot.footprint.length, 2.5);
  EXPECT_DOUBLE_EQ(problem->robot.footprint.width, 1.5);
  EXPECT_DOUBLE_EQ(problem->robot.footprint.rear_overhang, 0.25);
  EXPECT_DOUBLE_EQ(problem->robot.kappa_max, 0.25);
  ASSERT_EQ(problem->queries.size(), 3u);  // the blank line is skipped
  const Query& q0 = problem->queries[0];
  EXPECT_EQ(q0.id, 0);
  EXPECT_DOUBLE_EQ(q0.start.x, -1.25);
  EXPECT_DOUBLE_EQ(q0.start.y, 1.75);
  EXPECT_DOUBLE_EQ(q0.start.yaw, 0.0);
  EXPECT_DOUBLE_EQ(q0.goal.x, 1.25);
  EXPECT_DOUBLE_EQ(q0.goal.y, 2.25);
  EXPECT_DOUBLE_EQ(q0.goal.yaw, 1.570796);
  EXPECT_EQ(problem->queries[1].id, 1);
  EXPECT_DOUBLE_EQ(problem->queries[1].start.yaw, -0.5);
  EXPECT_EQ(problem->queries[2].id, 7);
  EXPECT_DOUBLE_EQ(problem->queries[2].goal.x, -1.0);
  // The resolved map path loads.
  EXPECT_TRUE(load_map_yaml(problem->map_yaml, &err)) << err;
}

TEST(ProblemIo, BenchmarkProblemIfPresent) {
  const fs::path problem_yaml = fs::path(FFRS_IO_BENCH_MAP).parent_path() / "problem.yaml";
  if (!fs::exists(problem_yaml)) GTEST_SKIP() << "no " << problem_yaml;
  std::string err;
  auto problem = load_problem(problem_yaml.string(), &err);
  ASSERT_TRUE(problem) << err;
  EXPECT_EQ(problem->queries.size(), 1000u);
  EXPECT_DOUBLE_EQ(problem->robot.kappa_max, 0.2);
  EXPECT_DOUBLE_EQ(problem->robot.footprint.length, 3.0);
}

TEST(ProblemIo, BadCsvRowNamesLine) {
  std::string err;
  EXPECT_FALSE(load_problem(data_path("bad_queries_problem.yaml"), &err));
  EXPECT_NE(err.find("line 4"), std::string::npos) << err;
  EXPECT_NE(err.find("'sy'"), std::string::npos) << err;
  EXPECT_NE(err.find("bad_queries.csv"), std::string::npos) << err;
}

// Problems written into a scratch folder next to a copy of the small map.
class ProblemFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir();
    fs::copy_file(data_path("small_map.yaml"), dir_ / "map.yaml");
    fs::copy_file(data_path("small_map.pgm"), dir_ / "small_map.pgm");
    write_file(dir_ / "q.csv", "id,sx,sy,syaw,gx,gy,gyaw\n3,0,0,0,1,1,1\n");
  }
  std::optional<Problem> load(const std::string& yaml, std::string* err) {
    write_file(dir_ / "problem.yaml", yaml);
    return load_problem((dir_ / "problem.yaml").string(), err);
  }
  std::string error_of(const std::string& yaml) {
    std::string err;
    EXPECT_FALSE(load(yaml, &err)) << yaml;
    EXPECT_FALSE(err.empty());
    return err;
  }
  fs::path dir_;
};

TEST_F(ProblemFiles, RobotDefaultsWhenOmitted) {
  std::string err;
  auto p = load("map: map.yaml\nqueries: q.csv\nextra_key: [1, 2]\n", &err);
  ASSERT_TRUE(p) << err;
  const RobotModel defaults;
  EXPECT_DOUBLE_EQ(p->robot.footprint.length, defaults.footprint.length);
  EXPECT_DOUBLE_EQ(p->robot.footprint.width, defaults.footprint.width);
  EXPECT_DOUBLE_EQ(p->robot.footprint.rear_overhang, defaults.footprint.rear_overhang);
  EXPECT_DOUBLE_EQ(p->robot.kappa_max, defaults.kappa_max);
  ASSERT_EQ(p->queries.size(), 1u);
  EXPECT_EQ(p->queries[0].id, 3);
}

TEST_F(ProblemFiles, PartialRobotAndNestedKappa) {
  std::string err;
  auto p = load("map: map.yaml\nqueries: q.csv\nrobot:\n  width: 1.2\n  kappa_max: 0.3\n", &err);
  ASSERT_TRUE(p) << err;
  EXPECT_DOUBLE_EQ(p->robot.footprint.width, 1.2);
  EXPECT_DOUBLE_EQ(p->robot.footprint.length, RobotModel{}.footprint.length);
  EXPECT_DOUBLE_EQ(p->robot.kappa_max, 0.3);
}

TEST_F(ProblemFiles, BadValuesNameTheKey) {
  const std::string head = "map: map.yaml\nqueries: q.csv\n";
  std::string err = error_of(head + "robot: { length: -3.0 }\n");
  EXPECT_NE(err.find("robot.length"), std::string::npos) << err;
  err = error_of(head + "robot: { width: .nan }\n");
  EXPECT_NE(err.find("robot.width"), std::string::npos) << err;
  err = error_of(head + "robot: { rear_overhang: wide }\n");
  EXPECT_NE(err.find("robot.rear_overhang"), std::string::npos) << err;
  err = error_of(head + "kappa_max: abc\n");
  EXPECT_NE(err.find("kappa_max"), std::string::npos) << err;
  err = error_of(head + "kappa_max: -0.2\n");
  EXPECT_NE(err.find("kappa_max"), std::string::npos) << err;
  err = error_of(head + "kappa_max: 0\n");  // rejected by ffrs::validate()
  EXPECT_NE(err.find("kappa_max"), std::string::npos) << err;
  err = error_of(head + "robot: { length: 2.0, rear_overhang: 2.5 }\n");
  EXPECT_NE(err.find("rear_overhang"), std::string::npos) << err;
  err = error_of(head + "robot: 3\n");
  EXPECT_NE(err.find("'robot'"), std::string::npos) << err;
  err = error_of(head + "kappa_max: 0.2\nrobot: { kappa_max: 0.3 }\n");
  EXPECT_NE(err.find("disagree"), std::string::npos) << err;
}

TEST_F(ProblemFiles, MissingKeysAndFiles) {
  std::string err = error_of("queries: q.csv\n");
  EXPECT_NE(err.find("missing key 'map'"), std::string::npos) << err;
  err = error_of("map: map.yaml\n");
  EXPECT_NE(err.find("missing key 'queries'"), std::string::npos) << err;
  err = error_of("map: nothere.yaml\nqueries: q.csv\n");
  EXPECT_NE(err.find("nothere.yaml"), std::string::npos) << err;
  err = error_of("map: map.yaml\nqueries: nothere.csv\n");
  EXPECT_NE(err.find("nothere.csv"), std::string::npos) << err;
  err = error_of("map: map.yaml\nqueries: [q.csv\n");
  EXPECT_NE(err.find("YAML"), std::string::npos) << err;
  EXPECT_FALSE(load_problem((dir_ / "absent.yaml").string(), &err));
  EXPECT_NE(err.find("not found"), std::string::npos) << err;
}

std::string csv_error(const std::string& text) {
  std::istringstream in(text);
  std::string err;
  EXPECT_FALSE(parse_queries_csv(in, "q.csv", &err)) << text;
  return err;
}

TEST(QueriesCsv, ParsesReorderedColumnsAndCrlf) {
  std::istringstream in("# comment\r\ngx,gy,gyaw,id,sx,sy,syaw,note\r\n1,2,3,9,4,5,6,hello\r\n");
  std::string err;
  auto q = parse_queries_csv(in, "q.csv", &err);
  ASSERT_TRUE(q) << err;
  ASSERT_EQ(q->size(), 1u);
  EXPECT_EQ((*q)[0].id, 9);
  EXPECT_DOUBLE_EQ((*q)[0].start.x, 4.0);
  EXPECT_DOUBLE_EQ((*q)[0].start.yaw, 6.0);
  EXPECT_DOUBLE_EQ((*q)[0].goal.x, 1.0);
  EXPECT_DOUBLE_EQ((*q)[0].goal.yaw, 3.0);
}

TEST(QueriesCsv, ErrorsNameTheLine) {
  const std::string header = "id,sx,sy,syaw,gx,gy,gyaw\n";
  std::string err = csv_error(header + "0,1,2,3,4,5,6\n1,1,2,3,4,5\n");
  EXPECT_NE(err.find("q.csv: line 3"), std::string::npos) << err;
  EXPECT_NE(err.find("at least 7 fields"), std::string::npos) << err;
  err = csv_error(header + "0,1,2,3,4,5,6\n\n1,1,nan,3,4,5,6\n");
  EXPECT_NE(err.find("line 4"), std::string::npos) << err;
  EXPECT_NE(err.find("'sy'"), std::string::npos) << err;
  err = csv_error(header + "x,1,2,3,4,5,6\n");
  EXPECT_NE(err.find("line 2"), std::string::npos) << err;
  EXPECT_NE(err.find("'id'"), std::string::npos) << err;
  err = csv_error(header + "0,1,2,3,4,5,1e999\n");
  EXPECT_NE(err.find("'gyaw'"), std::string::npos) << err;
  err = csv_error(header + "5,1,2,3,4,5,6\n5,1,2,3,4,5,6\n");
  EXPECT_NE(err.find("duplicate query id 5"), std::string::npos) << err;
  EXPECT_NE(err.find("line 3"), std::string::npos) << err;
  err = csv_error("id,sx,sy,syaw,gx,gy\n");
  EXPECT_NE(err.find("line 1"), std::string::npos) << err;
  EXPECT_NE(err.find("'gyaw'"), std::string::npos) << err;
  err = csv_error("");
  EXPECT_NE(err.find("empty"), std::string::npos) << err;
}

}  // namespace
}  // namespace ffrs::io
