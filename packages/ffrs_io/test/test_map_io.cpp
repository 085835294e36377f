#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "ffrs_io/map_io.hpp"
#include "test_util.hpp"

namespace ffrs::io {
namespace {

using test::data_path;
using test::read_file;
using test::scratch_dir;
using test::write_file;
using Cells = std::set<std::pair<int, int>>;

Cells blocked_cells(const GridMap& map) {
  Cells out;
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (map.blocked(i, j)) out.insert({i, j});
    }
  }
  return out;
}

// small_map.pgm (8 x 5, row 0 = top): 0 at (r0,c2), 205 at (r1,c1), 0 at (r1,c7),
// 100 at (r2,c3) (p = 0.61: unknown), 210 at (r3,c4) (p = 0.18: free), 0 at (r4,c0),
// 80 at (r4,c7) (p = 0.69: occupied). Grid row j = 4 - r.
const Cells kSmallMapBlocked = {{2, 4}, {1, 3}, {7, 3}, {3, 2}, {0, 0}, {7, 0}};

TEST(MapIo, LoadsSmallMapWithTopRowFirst) {
  std::string err;
  auto map = load_map_yaml(data_path("small_map.yaml"), &err);
  ASSERT_TRUE(map) << err;
  EXPECT_EQ(map->width(), 8);
  EXPECT_EQ(map->height(), 5);
  EXPECT_DOUBLE_EQ(map->resolution(), 0.5);
  EXPECT_DOUBLE_EQ(map->origin().x, -2.0);
  EXPECT_DOUBLE_EQ(map->origin().y, 1.0);
  // Image row 0, column 2 is cell (2, height - 1).
  EXPECT_TRUE(map->blocked(2, map->height() - 1));
  EXPECT_FALSE(map->blocked(2, 0));
  EXPECT_EQ(blocked_cells(*map), kSmallMapBlocked);
}

TEST(MapIo, AsciiP2GivesSameGrid) {
  std::string err;
  auto binary = load_map_yaml(data_path("small_map.yaml"), &err);
  ASSERT_TRUE(binary) << err;
  auto ascii = load_map_yaml(data_path("small_map_ascii.yaml"), &err);
  ASSERT_TRUE(ascii) << err;
  EXPECT_EQ(ascii->cells(), binary->cells());
}

TEST(MapIo, ThresholdsDecideUnknownAndFree) {
  std::string err;
  // occupied_thresh = free_thresh = 0.5: nothing is unknown any more; 205 (p = 0.196) is free,
  // 100 (p = 0.61) occupied.
  auto map = load_pgm_grid(data_path("small_map.pgm"), 1.0, {0.0, 0.0}, 0.5, 0.5, false, &err);
  ASSERT_TRUE(map) << err;
  EXPECT_EQ(blocked_cells(*map), (Cells{{2, 4}, {7, 3}, {3, 2}, {0, 0}, {7, 0}}));
  // A very low free_thresh makes the 210 pixel (p = 0.18) unknown, hence blocked.
  map = load_pgm_grid(data_path("small_map.pgm"), 1.0, {0.0, 0.0}, 0.65, 0.1, false, &err);
  ASSERT_TRUE(map) << err;
  EXPECT_TRUE(map->blocked(4, 1));
  EXPECT_FALSE(map->blocked(0, 1));  // 254: p = 0.004 < 0.1
}

TEST(MapIo, NegateInvertsOccupancy) {
  std::string err;
  auto map = load_pgm_grid(data_path("small_map.pgm"), 1.0, {0.0, 0.0}, 0.65, 0.196, true, &err);
  ASSERT_TRUE(map) << err;
  // With negate p = v / 255: only the 0 pixels are free; 100 and 80 are unknown, the rest
  // occupied.
  Cells free_cells;
  for (int j = 0; j < map->height(); ++j) {
    for (int i = 0; i < map->width(); ++i) {
      if (!map->blocked(i, j)) free_cells.insert({i, j});
    }
  }
  EXPECT_EQ(free_cells, (Cells{{2, 4}, {7, 3}, {0, 0}}));
}

TEST(MapIo, SaveLoadRoundTrip) {
  const int w = 7, h = 4;
  std::vector<std::uint8_t> blocked(w * h, 0);
  const std::vector<std::pair<int, int>> pattern = {{0, 0}, {2, 3}, {6, 3}, {3, 1}, {4, 1}};
  for (const auto& [i, j] : pattern) blocked[j * w + i] = 1;
  std::string err;
  auto map = GridMap::create(w, h, 0.25, {10.5, -3.125}, blocked, &err);
  ASSERT_TRUE(map) << err;

  const auto dir = scratch_dir();
  const std::string yaml = (dir / "round.yaml").string();
  ASSERT_TRUE(save_map_yaml(*map, yaml, &err)) << err;
  ASSERT_TRUE(std::filesystem::exists(dir / "round.pgm"));

  // The image is written top row first: cell (2, h-1) is image row 0, column 2.
  const std::string pgm = read_file(dir / "round.pgm");
  const std::string pixels = pgm.substr(pgm.size() - w * h);
  EXPECT_EQ(static_cast<unsigned char>(pixels[0 * w + 2]), 0u);
  EXPECT_EQ(static_cast<unsigned char>(pixels[0 * w + 1]), 254u);
  EXPECT_EQ(static_cast<unsigned char>(pixels[(h - 1) * w + 0]), 0u);  // cell (0, 0)

  auto back = load_map_yaml(yaml, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->width(), w);
  EXPECT_EQ(back->height(), h);
  EXPECT_DOUBLE_EQ(back->resolution(), 0.25);
  EXPECT_DOUBLE_EQ(back->origin().x, 10.5);
  EXPECT_DOUBLE_EQ(back->origin().y, -3.125);
  EXPECT_EQ(back->cells(), map->cells());
}

TEST(MapIo, SaveReportsUnwritablePath) {
  std::string err;
  auto map = GridMap::create(2, 2, 1.0, {0.0, 0.0}, std::vector<std::uint8_t>(4, 0), &err);
  ASSERT_TRUE(map) << err;
  EXPECT_FALSE(save_map_yaml(*map, "/nonexistent-ffrs-dir/x/map.yaml", &err));
  EXPECT_NE(err.find("cannot write"), std::string::npos) << err;
}

TEST(MapIo, BenchmarkMapIfPresent) {
  if (!std::filesystem::exists(FFRS_IO_BENCH_MAP)) GTEST_SKIP() << "no " << FFRS_IO_BENCH_MAP;
  std::string err;
  auto map = load_map_yaml(FFRS_IO_BENCH_MAP, &err);
  ASSERT_TRUE(map) << err;
  EXPECT_EQ(map->width(), 300);
  EXPECT_EQ(map->height(), 150);
  EXPECT_DOUBLE_EQ(map->resolution(), 1.0);
}

// ---- malformed input: each case must fail with a message that names the problem.

class MalformedMap : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_dir(); }

  // Writes map.yaml (with `yaml`) and map.pgm (with `pgm`), loads it and returns the error.
  std::string load_error(const std::string& yaml, const std::string& pgm) {
    write_file(dir_ / "map.yaml", yaml);
    write_file(dir_ / "map.pgm", pgm);
    std::string err;
    auto map = load_map_yaml((dir_ / "map.yaml").string(), &err);
    EXPECT_FALSE(map) << "expected an error for:\n" << yaml;
    EXPECT_FALSE(err.empty());
    return err;
  }

  static std::string yaml_with(const std::string& resolution = "1.0",
                               const std::string& origin = "[0.0, 0.0, 0.0]",
                               const std::string& extra = "") {
    return "image: map.pgm\nresolution: " + resolution + "\norigin: " + origin +
           "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
  }

  static std::string good_pgm() { return std::string("P5\n3 2\n255\n") + std::string(6, '\xfe'); }

  std::filesystem::path dir_;
};

TEST_F(MalformedMap, ValidBaselineLoads) {
  write_file(dir_ / "map.yaml", yaml_with());
  write_file(dir_ / "map.pgm", good_pgm());
  std::string err;
  auto map = load_map_yaml((dir_ / "map.yaml").string(), &err);
  ASSERT_TRUE(map) << err;
  EXPECT_EQ(map->width(), 3);
  EXPECT_EQ(map->height(), 2);
}

TEST_F(MalformedMap, MissingYamlFile) {
  std::string err;
  EXPECT_FALSE(load_map_yaml((dir_ / "nope.yaml").string(), &err));
  EXPECT_NE(err.find("not found"), std::string::npos) << err;
}

TEST_F(MalformedMap, MissingImageFile) {
  write_file(dir_ / "map.yaml",
             "image: other.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  std::string err;
  EXPECT_FALSE(load_map_yaml((dir_ / "map.yaml").string(), &err));
  EXPECT_NE(err.find("other.pgm"), std::string::npos) << err;
}

TEST_F(MalformedMap, MissingKeys) {
  for (const std::string key :
       {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
    std::string yaml = yaml_with();
    const auto at = yaml.find(key + ":");
    ASSERT_NE(at, std::string::npos);
    yaml.erase(at, yaml.find('\n', at) - at + 1);
    const std::string err = load_error(yaml, good_pgm());
    EXPECT_NE(err.find("missing key '" + key + "'"), std::string::npos) << err;
  }
}

TEST_F(MalformedMap, IllTypedKeys) {
  std::string err = load_error(yaml_with("abc"), good_pgm());
  EXPECT_NE(err.find("'resolution' must be a number"), std::string::npos) << err;
  err = load_error(yaml_with("[1, 2]"), good_pgm());
  EXPECT_NE(err.find("resolution"), std::string::npos) << err;
  err = load_error(yaml_with("1.0", "[0.0, 0.0]"), good_pgm());
  EXPECT_NE(err.find("origin"), std::string::npos) << err;
  err = load_error(yaml_with("1.0", "[0.0, x, 0.0]"), good_pgm());
  EXPECT_NE(err.find("origin"), std::string::npos) << err;
  err = load_error("image: [a, b]\nresolution: 1\norigin: [0, 0, 0]\n", good_pgm());
  EXPECT_NE(err.find("image"), std::string::npos) << err;
  err = load_error(yaml_with("1.0", "[0, 0, 0]", "mode: fancy\n"), good_pgm());
  EXPECT_NE(err.find("mode"), std::string::npos) << err;
  const std::string bad_negate =
      "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
      "negate: 2\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  err = load_error(bad_negate, good_pgm());
  EXPECT_NE(err.find("negate"), std::string::npos) << err;
}

TEST_F(MalformedMap, NanOrNonPositiveResolution) {
  std::string err = load_error(yaml_with(".nan"), good_pgm());
  EXPECT_NE(err.find("resolution"), std::string::npos) << err;
  err = load_error(yaml_with(".inf"), good_pgm());
  EXPECT_NE(err.find("resolution"), std::string::npos) << err;
  err = load_error(yaml_with("0"), good_pgm());
  EXPECT_NE(err.find("resolution"), std::string::npos) << err;
  err = load_error(yaml_with("-0.5"), good_pgm());
  EXPECT_NE(err.find("resolution"), std::string::npos) << err;
}

TEST_F(MalformedMap, OriginYawRejected) {
  const std::string err = load_error(yaml_with("1.0", "[0.0, 0.0, 0.5]"), good_pgm());
  EXPECT_NE(err.find("origin yaw != 0 is not supported"), std::string::npos) << err;
}

TEST_F(MalformedMap, ThresholdOrder) {
  const std::string yaml =
      "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
      "occupied_thresh: 0.3\nfree_thresh: 0.6\n";
  const std::string err = load_error(yaml, good_pgm());
  EXPECT_NE(err.find("free_thresh"), std::string::npos) << err;
}

TEST_F(MalformedMap, BrokenYaml) {
  std::string err = load_error("image: [unclosed\nresolution: 1\n", good_pgm());
  EXPECT_NE(err.find("YAML"), std::string::npos) << err;
  err = load_error("- 1\n- 2\n", good_pgm());
  EXPECT_NE(err.find("mapping"), std::string::npos) << err;
}

TEST_F(MalformedMap, TruncatedPixelData) {
  std::string err = load_error(yaml_with(), "P5\n3 2\n255\n\xfe\xfe\xfe\xfe");
  EXPECT_NE(err.find("truncated pixel data"), std::string::npos) << err;
  EXPECT_NE(err.find("expected 6 bytes, got 4"), std::string::npos) << err;
  err = load_error(yaml_with(), "P5\n3 2\n255");
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  err = load_error(yaml_with(), "P2\n3 2\n255\n254 254 254\n254 254\n");
  EXPECT_NE(err.find("truncated pixel data"), std::string::npos) << err;
}

TEST_F(MalformedMap, BadMagic) {
  std::string err = load_error(yaml_with(), "P6\n3 2\n255\n" + std::string(18, '\xfe'));
  EXPECT_NE(err.find("bad magic 'P6'"), std::string::npos) << err;
  err = load_error(yaml_with(), "GIF89a...");
  EXPECT_NE(err.find("bad magic"), std::string::npos) << err;
  err = load_error(yaml_with(), "");
  EXPECT_NE(err.find("bad magic"), std::string::npos) << err;
}

TEST_F(MalformedMap, SixteenBitMaxvalRejected) {
  const std::string err = load_error(yaml_with(), "P5\n3 2\n65535\n" + std::string(12, '\0'));
  EXPECT_NE(err.find("maxval 65535"), std::string::npos) << err;
}

TEST_F(MalformedMap, BadHeaderAndValues) {
  std::string err = load_error(yaml_with(), "P5\n3\n");
  EXPECT_NE(err.find("width/height"), std::string::npos) << err;
  err = load_error(yaml_with(), "P5\n0 2\n255\n");
  EXPECT_NE(err.find("positive"), std::string::npos) << err;
  err = load_error(yaml_with(), "P2\n2 1\n100\n50 101\n");
  EXPECT_NE(err.find("exceeds maxval"), std::string::npos) << err;
  err = load_error(yaml_with(), "P2\n2 1\n255\n50 x\n");
  EXPECT_NE(err.find("malformed pixel"), std::string::npos) << err;
}

TEST_F(MalformedMap, AbsurdSizeRejectedBeforeReading) {
  std::string err = load_error(yaml_with(), "P5\n20000 20000\n255\n\xfe");
  EXPECT_NE(err.find("too large"), std::string::npos) << err;
  err = load_error(yaml_with(), "P5\n99999999999999999999 2\n255\n\xfe");
  EXPECT_NE(err.find("too large"), std::string::npos) << err;
}

TEST_F(MalformedMap, CommentsAndLowMaxval) {
  // maxval 15: values are rescaled to 0..255, so 15 is white (free) and 0 black (occupied).
  write_file(dir_ / "map.yaml", yaml_with());
  write_file(dir_ / "map.pgm", "P2 # comment after magic\n# full line\n2 1 # dims\n15\n15 0\n");
  std::string err;
  auto map = load_map_yaml((dir_ / "map.yaml").string(), &err);
  ASSERT_TRUE(map) << err;
  EXPECT_FALSE(map->blocked(0, 0));
  EXPECT_TRUE(map->blocked(1, 0));
}

TEST_F(MalformedMap, AbsoluteImagePathAndNullError) {
  write_file(dir_ / "img.pgm", good_pgm());
  write_file(dir_ / "map.yaml", "image: " + (dir_ / "img.pgm").string() +
                                    "\nresolution: 2\norigin: [1, 2, 0]\nnegate: false\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n");
  auto map = load_map_yaml((dir_ / "map.yaml").string(), nullptr);
  ASSERT_TRUE(map);
  EXPECT_DOUBLE_EQ(map->resolution(), 2.0);
  EXPECT_FALSE(load_map_yaml((dir_ / "missing.yaml").string(), nullptr));  // no crash
}

}  // namespace
}  // namespace ffrs::io
