// ffrs_certify: sound proofs of infeasibility for the queries a benchmark run did not solve, and
// sound lower bounds on the length of the ones it solved (ffrs_core/reachability_certificate.hpp).
// It reads the run's summary.csv (ffrs_bench --out DIR) and writes certificate.csv next to it.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "ffrs_core/dubins.hpp"
#include "ffrs_core/reachability_certificate.hpp"
#include "ffrs_io/csv_io.hpp"
#include "ffrs_io/map_io.hpp"
#include "ffrs_io/problem_io.hpp"
#include "tool_common.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ffrs_certify: prove failed benchmark queries infeasible, bound solved lengths"};
  std::string problem_path, run_dir;
  ffrs::CertificateParams cp;
  bool lower_bounds = false;
  std::vector<int> only;
  app.add_option("--problem", problem_path, "problem.yaml (bench README format)")->required();
  app.add_option("--run", run_dir, "output folder of an ffrs_bench run (its summary.csv)")
      ->required();
  std::vector<std::string> tiers{"0.05,0.05,360", "0.1,0.02,720"};
  app.add_option("--cells", tiers,
                 "abstractions to try in turn, each 'along,across,heading_bins': position cells "
                 "along and across the heading [m] and heading cells over 2 pi");
  std::vector<double> steps{2.0, 3.0};
  app.add_option("--step", steps,
                 "sample spacings [m] to try in turn (each a separate sound abstraction)");
  app.add_option("--max-cells", cp.max_cells, "flood budget per query and direction");
  app.add_option("--time-budget", cp.time_budget_s, "budget per query [s]");
  app.add_flag("--lower-bounds", lower_bounds,
               "also bound the length of every solved query (slower)");
  app.add_option("--ids", only, "only these query ids");
  double shrink = 0.0, kappa_max = 0.0;
  std::string end_tol;
  app.add_option("--shrink", shrink,
                 "prove for the footprint shrunk by this much on every side [m]: proofs that "
                 "survive it do not hang on how a checker samples the footprint");
  app.add_option("--kappa-max", kappa_max,
                 "prove for this curvature bound [1/m], at least the problem's (a relaxation)");
  app.add_option("--end-tolerance", end_tol,
                 "'position,heading': prove for paths from any pose within position [m] and "
                 "heading [deg] of the start to any such pose near the goal");
  CLI11_PARSE(app, argc, argv);

  auto loaded = ffrs::tools::load_problem_and_map(problem_path, "ffrs_certify");
  if (!loaded) return 2;
  const ffrs::io::Problem* problem = &loaded->problem;
  const std::shared_ptr<const ffrs::MapContext> ctx = loaded->map;
  std::string err;
  std::map<int, std::pair<std::string, double>> summary;  // id -> (status, length_m)
  const auto rows = ffrs::io::read_bench_summary(run_dir + "/summary.csv", &err);
  if (!rows) {
    std::cerr << "ffrs_certify: " << err << "\n";
    return 2;
  }
  for (const auto& r : *rows) summary[r.id] = {r.status, r.length_m};
  // Relaxations: each admits every path of the problem, so a proof for them is a proof for it.
  ffrs::RobotModel robot = problem->robot;
  robot.footprint.length -= 2.0 * shrink;
  robot.footprint.width -= 2.0 * shrink;
  robot.footprint.rear_overhang -= shrink;
  if (kappa_max != 0.0) robot.kappa_max = kappa_max;
  ffrs::EndTolerance tol;
  if (!end_tol.empty()) {
    double deg = 0.0;
    if (std::sscanf(end_tol.c_str(), "%lf,%lf", &tol.position, &deg) != 2 ||
        !(tol.position >= 0.0) || !(deg >= 0.0) || !(deg <= 180.0)) {
      std::cerr << "ffrs_certify: --end-tolerance wants position,heading with position >= 0 [m] "
                   "and heading in [0, 180] [deg], got '"
                << end_tol << "'\n";
      return 2;
    }
    tol.heading = deg * ffrs::kPi / 180.0;
  }
  if (!(shrink >= 0.0) || !(robot.footprint.width > 0.0) || !(robot.footprint.length > 0.0) ||
      !(robot.kappa_max >= problem->robot.kappa_max) || !std::isfinite(robot.kappa_max)) {
    std::cerr << "ffrs_certify: --shrink must be >= 0 and leave a footprint, --kappa-max must "
                 "be finite and at least the problem's "
              << problem->robot.kappa_max << " 1/m (only relaxations keep a proof sound)\n";
    return 2;
  }
  if (shrink > 0.0 || kappa_max != 0.0 || !end_tol.empty())
    std::printf(
        "relaxed: footprint %.3g x %.3g m (overhang %.3g m), kappa_max %.4g 1/m, ends "
        "within %.3g m and %.3g deg\n",
        robot.footprint.length, robot.footprint.width, robot.footprint.rear_overhang,
        robot.kappa_max, tol.position, tol.heading * 180.0 / ffrs::kPi);
  std::vector<std::unique_ptr<ffrs::ReachabilityCertifier>> certs;
  std::vector<std::string> labels;
  for (const std::string& t : tiers) {
    ffrs::CertificateParams c = cp;
    if (std::sscanf(t.c_str(), "%lf,%lf,%d", &c.cell, &c.cell_across, &c.heading_bins) != 3 ||
        !(c.cell > 0) || !(c.cell_across > 0) || c.heading_bins < 8) {
      std::cerr << "ffrs_certify: --cells wants along,across,heading_bins, got '" << t << "'\n";
      return 2;
    }
    for (double st : steps) {
      c.step = st;
      certs.push_back(std::make_unique<ffrs::ReachabilityCertifier>(ctx, robot, c));
      char buf[96];
      std::snprintf(buf, sizeof buf, "cells %.3gx%.3g m, %d headings, step %.3g m", c.cell,
                    c.cell_across, c.heading_bins, st);
      labels.push_back(buf);
    }
  }
  ffrs::ReachabilityCertifier& cert = *certs.front();
  const double radius = 1.0 / problem->robot.kappa_max;

  std::ofstream out(run_dir + "/certificate.csv");
  out << "id,run_status,verdict,cells,ms,length_m,lower_bound_m,dubins_m,reason\n";
  int failed = 0, proven = 0, solved = 0, proven_solved = 0, bounded = 0;
  double sum_ratio = 0.0, sum_lb_ratio = 0.0;
  std::vector<int> unproven;
  for (const ffrs::io::Query& q : problem->queries) {
    if (!only.empty() && std::find(only.begin(), only.end(), q.id) == only.end()) continue;
    auto it = summary.find(q.id);
    if (it == summary.end()) continue;
    const bool ok = it->second.first == "ok";
    const double dub = ffrs::dubins_distance(q.start, q.goal, radius);
    const auto t0 = std::chrono::steady_clock::now();
    std::string verdict = "-", reason;
    std::size_t cells = 0;
    double lb = -1.0;
    if (!ok) {
      ++failed;
      ffrs::CertificateResult r;
      for (std::size_t i = 0; i < certs.size(); ++i) {
        r = certs[i]->certify(q.start, q.goal, tol);
        if (r.verdict != ffrs::CertificateVerdict::kNotProven) {
          r.reason += " (" + labels[i] + ")";
          break;
        }
      }
      cells = r.cells;
      reason = r.reason;
      verdict = r.verdict == ffrs::CertificateVerdict::kUnreachable ? "unreachable"
                : r.verdict == ffrs::CertificateVerdict::kInvalid   ? "invalid"
                                                                    : "not_proven";
      if (r.verdict == ffrs::CertificateVerdict::kUnreachable)
        ++proven;
      else
        unproven.push_back(q.id);
    } else {
      ++solved;
      if (lower_bounds) {
        lb = cert.length_lower_bound(q.start, q.goal);
        if (std::isinf(lb)) {
          // A solved query proven infeasible would be a bug in the proof or in the path check.
          ++proven_solved;
          verdict = "CONTRADICTION";
        } else if (lb >= 0.0 && dub > 0.0) {
          ++bounded;
          sum_ratio += it->second.second / dub;
          sum_lb_ratio += std::max(lb, dub) / dub;
          verdict = "bounded";
        }
      }
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    char buf[256];
    std::snprintf(buf, sizeof buf, "%d,%s,%s,%zu,%.1f,%.3f,%.3f,%.3f,", q.id,
                  it->second.first.c_str(), verdict.c_str(), cells, ms, it->second.second, lb, dub);
    out << buf << '"' << reason << "\"\n";
    if (!ok) std::cout << q.id << ": " << verdict << " (" << reason << ", " << ms << " ms)\n";
  }
  const int n = solved + failed;
  std::printf("abstractions tried in turn:");
  for (const std::string& l : labels) std::printf(" [%s]", l.c_str());
  std::printf("\n");
  std::printf("queries %d: solved %d, failed %d, of which proven infeasible %d\n", n, solved,
              failed, proven);
  if (n > 0)
    std::printf("feasible at most %d of %d (%.1f %%); solved %.1f %% of those\n", n - proven, n,
                100.0 * (n - proven) / n, n - proven > 0 ? 100.0 * solved / (n - proven) : 0.0);
  if (!unproven.empty()) {
    std::printf("failures without a proof:");
    for (int id : unproven) std::printf(" %d", id);
    std::printf("\n");
  }
  if (lower_bounds && bounded > 0)
    std::printf("length / Dubins over %d bounded solved queries: run %.4f, lower bound %.4f\n",
                bounded, sum_ratio / bounded, sum_lb_ratio / bounded);
  if (proven_solved > 0) {
    std::printf("ERROR: %d solved queries proven infeasible\n", proven_solved);
    return 1;
  }
  std::printf("wrote %s/certificate.csv\n", run_dir.c_str());
  return 0;
}
