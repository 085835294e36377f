// Fuzz target: the planner's public entry point ffrs::Planner::plan on small arbitrary grids
// (at most 64 x 64 cells, resolution 0.25..2 m, rectangles of obstacles or raw cells) with
// arbitrary start and goal poses (inside the map, or any double: NaN, Inf, huge) and arbitrary
// per-request time budgets, with a short search budget (50 ms, 20000 expansions) so that one
// input stays far below the hang timeout. Sometimes a few planner parameters are fuzzed too
// (within and outside their ranges).
// Invariants (planner.hpp): never crashes, throws or hangs; a non-finite pose or invalid
// parameters give kInvalidInput; anything but kOk has a reason; a kOk path starts exactly at the
// start, ends exactly at the goal, is finite and passes validate_path again (or is the single
// point of a request whose start equals its goal).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ffrs_core/planner.hpp"
#include "fuzz_common.hpp"

namespace {

ffrs::Pose2D fuzz_pose(ffrs::fuzz::ByteReader& in, const ffrs::GridMap& g) {
  ffrs::Pose2D p;
  if (in.byte() % 5 == 0) {  // anything
    p.x = in.interesting_double(-1e3, 1e3);
    p.y = in.interesting_double(-1e3, 1e3);
    p.yaw = in.interesting_double(-10, 10);
  } else {  // inside the map rectangle
    p.x = g.origin().x + in.fraction(0, 1) * g.size_x();
    p.y = g.origin().y + in.fraction(0, 1) * g.size_y();
    p.yaw = in.fraction(-ffrs::kPi, ffrs::kPi);
  }
  return p;
}

void fuzz_params(ffrs::fuzz::ByteReader& in, ffrs::PlannerParams* p) {
  const int n = static_cast<int>(in.range(0, 4));
  for (int k = 0; k < n; ++k) {
    switch (in.byte() % 10) {
      case 0:
        p->search.xy_resolution = in.interesting_double(0.25, 4);
        break;
      case 1:
        p->search.heading_bins = static_cast<int>(in.range(-1, 200));
        break;
      case 2:
        p->search.step = in.interesting_double(0.2, 5);
        break;
      case 3:
        p->robot.kappa_max = in.interesting_double(0.05, 1);
        break;
      case 4:
        p->robot.footprint.length = in.interesting_double(0.2, 8);
        break;
      case 5:
        p->robot.footprint.width = in.interesting_double(0.2, 5);
        break;
      case 6:
        p->path_spacing = in.interesting_double(0.05, 1);
        break;
      case 7:
        p->smoother.max_iterations = static_cast<int>(in.range(-1, 500));
        break;
      case 8:
        p->collision_margin = in.interesting_double(0, 1);
        break;
      case 9:
        p->smooth = in.boolean();
        break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ffrs::fuzz::ByteReader in(data, size);
  const int w = static_cast<int>(in.range(1, 64));
  const int h = static_cast<int>(in.range(1, 64));
  static const double kResolutions[] = {0.25, 0.5, 1.0, 2.0};
  const double res = kResolutions[in.byte() % 4];
  const ffrs::Point2 origin{in.fraction(-500, 500), in.fraction(-500, 500)};
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  if (in.boolean()) {  // up to 8 rectangles
    const int rects = static_cast<int>(in.range(0, 8));
    for (int r = 0; r < rects; ++r) {
      const int x0 = static_cast<int>(in.range(0, w - 1)),
                y0 = static_cast<int>(in.range(0, h - 1));
      const int x1 = static_cast<int>(in.range(x0, w - 1)),
                y1 = static_cast<int>(in.range(y0, h - 1));
      for (int j = y0; j <= y1; ++j)
        for (int i = x0; i <= x1; ++i) cells[static_cast<std::size_t>(j) * w + i] = 1;
    }
  } else {  // raw cells, one bit each
    for (std::size_t k = 0; k < cells.size(); k += 8) {
      const std::uint8_t b = in.byte();
      for (std::size_t q = 0; q < 8 && k + q < cells.size(); ++q) cells[k + q] = (b >> q) & 1u;
    }
  }
  std::string err;
  auto grid = ffrs::GridMap::create(w, h, res, origin, std::move(cells), &err);
  FFRS_FUZZ_CHECK(grid.has_value(), "valid grid rejected: " + err);

  ffrs::PlannerParams params;
  params.search.time_budget = 0.05;
  params.search.max_expansions = 20000;
  params.smoother.max_iterations = 100;
  const bool fuzzed = in.byte() % 4 == 0;
  if (fuzzed) fuzz_params(in, &params);
  std::string perr;
  const bool params_ok = ffrs::validate(params, &perr);

  const ffrs::Pose2D start = fuzz_pose(in, *grid);
  const ffrs::Pose2D goal = fuzz_pose(in, *grid);
  double budget = 0.0;  // the configured 50 ms
  if (in.boolean()) budget = in.interesting_double(0.0, 0.05);
  if (std::isfinite(budget) && budget > 0.1) budget = 0.1;  // longer budgets are not the point

  auto map = std::make_shared<const ffrs::MapContext>(std::move(*grid));
  ffrs::Planner planner(map, params);
  const ffrs::PlanResult r = planner.plan(start, goal, {}, budget);

  if (!params_ok || !ffrs::is_finite(start) || !ffrs::is_finite(goal)) {
    FFRS_FUZZ_CHECK(r.status == ffrs::PlanStatus::kInvalidInput,
                    std::string("expected invalid_input, got ") + ffrs::to_string(r.status));
  }
  if (std::getenv("FFRS_FUZZ_VERBOSE")) {
    std::fprintf(
        stderr,
        "  %dx%d cells of %g m, params %s%s, start (%g, %g, %g), goal (%g, %g, %g): %s (%s)\n", w,
        h, res, params_ok ? "ok" : "invalid", fuzzed ? " (fuzzed)" : "", start.x, start.y,
        start.yaw, goal.x, goal.y, goal.yaw, ffrs::to_string(r.status), r.reason.c_str());
  }
  ffrs::fuzz::record(r.status == ffrs::PlanStatus::kOk);
  if (r.status != ffrs::PlanStatus::kOk) {
    FFRS_FUZZ_CHECK(!r.reason.empty(), std::string("no reason for ") + ffrs::to_string(r.status));
    return 0;
  }
  FFRS_FUZZ_CHECK(!r.path.empty(), "ok with an empty path");
  for (const auto& p : r.path) FFRS_FUZZ_CHECK(ffrs::is_finite(p), "non-finite path point");
  const auto& a = r.path.front();
  const auto& b = r.path.back();
  FFRS_FUZZ_CHECK(std::hypot(a.x - start.x, a.y - start.y) <= 1e-6, "path does not start at start");
  FFRS_FUZZ_CHECK(std::hypot(b.x - goal.x, b.y - goal.y) <= 1e-6, "path does not end at goal");
  if (r.path.size() == 1) {  // documented: start equals goal (within 1e-6 m and rad)
    FFRS_FUZZ_CHECK(std::abs(ffrs::normalize_angle(goal.yaw - start.yaw)) < 1e-6,
                    "one-point path between different poses");
    return 0;
  }
  FFRS_FUZZ_CHECK(r.validation.ok, "ok path with a failed validation report");
  ffrs::ValidationParams vp;
  vp.kappa_max = params.robot.kappa_max;
  vp.max_heading_error = params.max_heading_error;
  const auto again = ffrs::validate_path(r.path, start, goal, planner.validation_checker(), vp);
  FFRS_FUZZ_CHECK(again.ok, "ok path fails validation again: " + again.reason);
  return 0;
}
