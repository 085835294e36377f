// ffrs_smoother_bench: wall time of the proposed smoother's conjugate-gradient iterations on a
// fixed 300 m path beside obstacles (600 points), termination off so that every call runs the
// same iteration count; prints the median and the quartiles over the repetitions. A
// development tool (not installed): compare builds by running both alternately.
//
//   ffrs_smoother_bench [REPETITIONS] [ITERATIONS] [DIRECTION_LENGTH_M]
// Compiled with -DOLD it also builds against a version without direction_length (before the
// Sobolev preconditioner), for a before / after comparison.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ffrs_core/smoother.hpp"

int main(int argc, char** argv) {
  using namespace ffrs;
  const int reps = argc > 1 ? std::atoi(argv[1]) : 50;
  const int iters = argc > 2 ? std::atoi(argv[2]) : 100;
  const double dir_len = argc > 3 ? std::atof(argv[3]) : 0.0;
  const int w = 320, h = 60;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  for (int i = 0; i < w; i += 40)  // blocks beside the path every 40 m
    for (int j = 26; j < 28; ++j)
      for (int k = i; k < i + 12 && k < w; ++k) cells[static_cast<std::size_t>(j) * w + k] = 1;
  std::string err;
  auto grid = GridMap::create(w, h, 1.0, {0.0, 0.0}, cells, &err);
  auto ctx = std::make_shared<const MapContext>(std::move(*grid));
  std::vector<Point2> path;
  for (int i = 0; i < 600; ++i) {
    const double x = 10.0 + 0.5 * i;
    path.push_back({x, 30.0 + 1.5 * std::sin(x / 15.0)});
  }
  SmootherParams sp;
  sp.mode = SmootherMode::kProposed;
  sp.use_termination = false;
  sp.max_iterations = iters;
#ifndef OLD
  sp.direction_length = dir_len;
#endif
  const Smoother sm(ctx, sp);
  std::vector<double> ms;
  int done = 0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const SmootherResult res = sm.smooth(path);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    done = res.iterations;
  }
  std::sort(ms.begin(), ms.end());
  std::printf(
      "smoother: %d points, %d iterations accepted, direction_length %.1f m: median %.3f ms "
      "(quartiles %.3f / %.3f) over %d runs\n",
      static_cast<int>(path.size()), done, dir_len, ms[ms.size() / 2], ms[ms.size() / 4],
      ms[3 * ms.size() / 4], reps);
  return 0;
}
