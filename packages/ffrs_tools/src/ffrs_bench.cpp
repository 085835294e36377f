// ffrs_bench: runs every query of a benchmark problem, writes paths.csv and summary.csv in the
// format of the bench README, and prints the paper's Table 1 for the run with the metric
// definitions of the bench README (ffrs_core/path_metrics.hpp).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "ffrs_core/path_metrics.hpp"
#include "ffrs_core/planner.hpp"
#include "ffrs_io/csv_io.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/problem_io.hpp"
#include "ffrs_io/vehicle_profile.hpp"
#include "tool_common.hpp"

namespace {

struct Outcome {
  ffrs::PlanResult result;
  double wall_ms = 0.0;
};

const char* bench_status(const ffrs::PlanResult& r) {
  switch (r.status) {
    case ffrs::PlanStatus::kOk:
      return "ok";
    case ffrs::PlanStatus::kNoPath:
    case ffrs::PlanStatus::kTimeout:
      return "no_path";
    case ffrs::PlanStatus::kInvalidPath:
      // Only with --fallback off: the smoother's path is reported as the planner made it, so
      // the metrics count it (the paper's "original" experiment).
      return r.path.size() >= 2 ? "ok" : "error";
    default:
      return "error";
  }
}

// The table row of the smoother's accepted iterations per path ("" for none).
std::string smoother_line(const std::vector<double>& iterations) {
  if (iterations.empty()) return "";
  const ffrs::Stats it = ffrs::compute_stats(iterations);
  const auto acted =
      std::count_if(iterations.begin(), iterations.end(), [](double v) { return v > 0; });
  char line[160];
  std::snprintf(line, sizeof line,
                "smoother iterations median / mean          %.0f / %.1f; > 0 on %ld of %zu "
                "paths (%.1f %%)\n",
                it.p50, it.mean, static_cast<long>(acted), iterations.size(),
                100.0 * static_cast<double>(acted) / static_cast<double>(iterations.size()));
  return line;
}

// --reevaluate DIR: the metrics of another run's DIR/paths.csv and DIR/summary.csv
// (ffrs_io::read_bench_summary: id, status, time_ms; smoother_iterations when present) on this
// problem, with today's metric definitions (e.g. the clearance of a run made before it was
// measured). Returns the exit code.
int reevaluate(const std::string& dir, const ffrs::io::Problem& problem, const ffrs::GridMap& grid,
               const ffrs::RobotModel& robot, double clearance_target) {
  std::string err;
  const auto paths = ffrs::io::read_paths_csv(dir + "/paths.csv", &err);
  if (!paths) {
    std::cerr << "ffrs_bench: " << err << "\n";
    return 2;
  }
  std::map<int, const ffrs::Path*> by_id;
  for (const auto& qp : *paths) by_id[qp.id] = &qp.path;
  const auto rows = ffrs::io::read_bench_summary(dir + "/summary.csv", &err);
  if (!rows) {
    std::cerr << "ffrs_bench: " << err << "\n";
    return 2;
  }
  std::map<int, const ffrs::io::Query*> queries;
  for (const auto& q : problem.queries) queries[q.id] = &q;
  ffrs::RunAccumulator acc(robot.kappa_max, clearance_target);
  std::vector<double> iterations;
  for (const auto& row : *rows) {
    const auto q = queries.find(row.id);
    const auto pth = by_id.find(row.id);
    if (row.status != "ok" || q == queries.end() || pth == by_id.end()) {
      acc.add(nullptr, row.time_ms);
      continue;
    }
    const ffrs::PathEvaluation e = ffrs::evaluate_path(
        grid, robot.footprint, robot.kappa_max, *pth->second, q->second->start, q->second->goal);
    acc.add(&e, row.time_ms);
    if (row.smoother_iterations >= 0) iterations.push_back(row.smoother_iterations);
  }
  const std::string table =
      ffrs::format_table1(acc.summary(), dir + " (re-evaluated)") + smoother_line(iterations);
  std::cout << table;
  std::ofstream(dir + "/metrics_reevaluated.json")
      << ffrs::summary_json(acc.summary(), dir + " (re-evaluated)") << "\n";
  return 0;
}

std::string csv_escape(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffrs_bench: run a benchmark problem and print the paper's Table 1"};
  std::string problem_path, out_dir, smoother = "proposed", fallback = "auto";
  int threads = 1, limit = -1;
  double time_budget = -1.0;
  bool no_smooth = false;
  app.add_option("--problem", problem_path, "problem.yaml (bench README format)")->required();
  std::string profile_path;
  app.add_option("--profile", profile_path,
                 "vehicle profile YAML (config/profiles): robot and planner settings instead of "
                 "the problem's robot");
  app.add_option("--smoother", smoother, "original | original_wk1 | proposed")
      ->check(CLI::IsMember({"original", "original_wk1", "proposed"}));
  app.add_option("--threads", threads, "worker threads (one planner each)")
      ->check(CLI::Range(1, 64));
  std::string reeval_dir;
  auto* out_opt =
      app.add_option("--out", out_dir, "output folder for paths.csv, summary.csv, metrics.json");
  app.add_option("--reevaluate", reeval_dir,
                 "plan nothing: print the metrics of DIR/paths.csv and DIR/summary.csv (another "
                 "run, another planner) on this problem with today's metric definitions")
      ->excludes(out_opt);
  app.add_option("--limit", limit, "run only the first N queries");
  app.add_option("--time-budget", time_budget, "search time budget per query [s]");
  app.add_flag("--no-smooth", no_smooth, "skip the smoother (search path, validated)");
  app.add_option("--fallback", fallback,
                 "on | off | auto: return a validated fallback when the smoothed path fails "
                 "(auto: on for proposed, off for original, to reproduce the paper)")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  CLI11_PARSE(app, argc, argv);

  auto loaded = ffrs::tools::load_problem_and_map(problem_path, "ffrs_bench");
  if (!loaded) return 2;
  const ffrs::io::Problem* problem = &loaded->problem;
  const std::shared_ptr<const ffrs::MapContext> ctx = loaded->map;
  std::string err;
  ffrs::PlannerParams params;
  params.robot = problem->robot;
  if (!profile_path.empty()) {
    ffrs::io::VehicleProfile profile;
    if (!ffrs::io::load_vehicle_profile(profile_path, &profile, &err)) {
      std::cerr << "ffrs_bench: profile: " << err << "\n";
      return 2;
    }
    params = profile.params;
    std::cout << "profile: " << profile.name << " (" << profile.description << ")\n";
  }
  ffrs::parse_smoother_mode(smoother, &params.smoother.mode);
  params.fallback = fallback == "on" || (fallback == "auto" && smoother == "proposed");
  if (time_budget > 0) params.search.time_budget = time_budget;
  params.smooth = !no_smooth;
  if (!ffrs::validate(params, &err)) {
    std::cerr << "ffrs_bench: bad parameters: " << err << "\n";
    return 2;
  }
  if (!reeval_dir.empty())
    return reevaluate(reeval_dir, *problem, ctx->grid, params.robot, params.search.clearance);
  if (out_dir.empty()) {
    std::cerr << "ffrs_bench: --out is required\n";
    return 2;
  }
  std::vector<ffrs::io::Query> queries = problem->queries;
  if (limit >= 0 && static_cast<std::size_t>(limit) < queries.size()) queries.resize(limit);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "ffrs_bench: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 2;
  }

  std::vector<Outcome> outcomes(queries.size());
  std::atomic<std::size_t> next{0}, done{0};
  const bool tty = isatty(STDERR_FILENO);
  std::mutex print_mu;
  auto worker = [&]() {
    ffrs::Planner planner(ctx, params);
    for (std::size_t k; (k = next.fetch_add(1)) < queries.size();) {
      const auto t0 = std::chrono::steady_clock::now();
      outcomes[k].result = planner.plan(queries[k].start, queries[k].goal);
      outcomes[k].wall_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const std::size_t d = ++done;
      if (tty && (d % 10 == 0 || d == queries.size())) {
        std::lock_guard<std::mutex> lk(print_mu);
        const int width = 40;
        const int filled = static_cast<int>(width * d / queries.size());
        std::fprintf(stderr, "\r[%s%s] %zu/%zu", std::string(filled, '#').c_str(),
                     std::string(width - filled, ' ').c_str(), d, queries.size());
        if (d == queries.size()) std::fprintf(stderr, "\n");
      }
    }
  };
  const auto t_run = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double run_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();

  // Outputs and metrics.
  std::ofstream paths(out_dir + "/paths.csv"), summary(out_dir + "/summary.csv");
  if (!paths || !summary) {
    std::cerr << "ffrs_bench: cannot write into " << out_dir << "\n";
    return 2;
  }
  ffrs::io::write_paths_csv_header(paths, &err);
  summary << "id,status,time_ms,planner_status,source,length_m,expansions,search_ms,smooth_ms,"
             "smoother_iterations,smoother_stop,clearance_m,clearance_short_at_m,plain_search,"
             "repairs,reason\n";
  ffrs::RunAccumulator acc(params.robot.kappa_max, params.search.clearance);
  std::map<std::string, int> failures;
  std::vector<double> iterations;  // accepted smoother iterations of the returned paths
  for (std::size_t k = 0; k < queries.size(); ++k) {
    const ffrs::PlanResult& r = outcomes[k].result;
    const std::string st = bench_status(r);
    ffrs::PathEvaluation e;
    e.clearance = e.clearance_short_at = std::nan("");
    if (st == "ok") {
      e = ffrs::evaluate_path(ctx->grid, params.robot.footprint, params.robot.kappa_max, r.path,
                              queries[k].start, queries[k].goal);
      iterations.push_back(r.smoother_iterations);
    }
    char buf[512];
    std::snprintf(buf, sizeof buf, "%d,%s,%.3f,%s,%s,%.3f,%zu,%.3f,%.3f,%d,%s,", queries[k].id,
                  st.c_str(), outcomes[k].wall_ms, ffrs::to_string(r.status),
                  ffrs::to_string(r.source), r.length, r.expansions, r.search_ms, r.smooth_ms,
                  r.smoother_iterations, ffrs::to_string(r.smoother_stop));
    summary << buf;
    if (std::isfinite(e.clearance)) summary << e.clearance;  // empty: no path or a collision
    summary << ",";
    if (std::isfinite(e.clearance_short_at)) summary << e.clearance_short_at;
    summary << "," << (r.plain_search ? 1 : 0) << "," << r.repairs << "," << csv_escape(r.reason)
            << "\n";
    if (st == "ok") {
      ffrs::io::write_paths_csv_rows(paths, queries[k].id, r.path, &err);
      acc.add(&e, outcomes[k].wall_ms);
    } else {
      acc.add(nullptr, outcomes[k].wall_ms);
      failures[std::string(ffrs::to_string(r.status))]++;
    }
  }
  const ffrs::RunSummary s = acc.summary();
  const std::string label = std::filesystem::path(problem_path).parent_path().filename().string() +
                            " / " + (no_smooth ? std::string("no smoothing") : smoother) +
                            (params.fallback ? "" : " (no fallback)");
  std::ofstream(out_dir + "/metrics.json") << ffrs::summary_json(s, label) << "\n";
  std::string table = ffrs::format_table1(s, label);
  if (!no_smooth) table += smoother_line(iterations);
  std::ofstream(out_dir + "/table.txt") << table;
  std::cout << table;
  std::cout << "failures by status:";
  if (failures.empty()) std::cout << " none";
  for (const auto& [k, v] : failures) std::cout << " " << k << "=" << v;
  std::cout << "\n";
  std::printf("threads %d, wall time %.1f s, peak memory %.1f MiB\n", threads, run_s,
              ffrs::tools::peak_rss_mib());
  std::printf("wrote %s/{paths.csv,summary.csv,metrics.json,table.txt}\n", out_dir.c_str());
  return 0;
}
