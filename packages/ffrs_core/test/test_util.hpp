// Small helpers shared by the core tests: synthetic maps.
#pragma once

#include <memory>
#include <vector>

#include "ffrs_core/collision_checker.hpp"

namespace ffrs::test {

/// A w x h free grid at `res` with an optional blocked rectangle of cells [i0,i1] x [j0,j1].
inline GridMap make_grid(int w, int h, double res, std::vector<std::array<int, 4>> blocks = {}) {
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  for (const auto& b : blocks)
    for (int j = b[2]; j <= b[3]; ++j)
      for (int i = b[0]; i <= b[1]; ++i)
        if (i >= 0 && j >= 0 && i < w && j < h) cells[static_cast<std::size_t>(j) * w + i] = 1;
  std::string err;
  return *GridMap::create(w, h, res, {0.0, 0.0}, cells, &err);
}

inline std::shared_ptr<const MapContext> make_context(GridMap g) {
  return std::make_shared<const MapContext>(std::move(g));
}

}  // namespace ffrs::test
