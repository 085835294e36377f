// Fuzz target: map loading (ffrs::io::load_map_yaml), YAML file plus the image it names.
// Input: YAML text, then optionally a NUL byte followed by the bytes of `m.pgm`, written next to
// the YAML file (no NUL: there is no m.pgm). Invariants: never crashes, hangs or throws; a
// failure has a reason; a success is a consistent grid with finite, positive resolution and a
// finite origin.
#include <algorithm>
#include <cmath>
#include <string>

#include "ffrs_io/map_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& dir = ffrs::fuzz::scratch_dir();
  const auto yaml = dir / "map.yaml";
  const auto pgm = dir / "m.pgm";
  const std::uint8_t* nul = std::find(data, data + size, std::uint8_t{0});
  ffrs::fuzz::write_file(yaml, data, static_cast<std::size_t>(nul - data));
  std::error_code ec;
  if (nul != data + size) {
    ffrs::fuzz::write_file(pgm, nul + 1, static_cast<std::size_t>(data + size - nul - 1));
  } else {
    std::filesystem::remove(pgm, ec);
  }
  std::string err;
  const auto g = ffrs::io::load_map_yaml(yaml.string(), &err);
  ffrs::fuzz::record(g.has_value());
  if (!g) {
    FFRS_FUZZ_CHECK(!err.empty(), "failure without a reason");
    return 0;
  }
  FFRS_FUZZ_CHECK(g->width() > 0 && g->height() > 0, "empty grid accepted");
  FFRS_FUZZ_CHECK(g->cells().size() == static_cast<std::size_t>(g->width()) * g->height(),
                  "cell count != width x height");
  FFRS_FUZZ_CHECK(std::isfinite(g->resolution()) && g->resolution() > 0.0,
                  "bad resolution accepted");
  FFRS_FUZZ_CHECK(std::isfinite(g->origin().x) && std::isfinite(g->origin().y),
                  "non-finite origin accepted");
  FFRS_FUZZ_CHECK(std::isfinite(g->size_x()) && std::isfinite(g->size_y()),
                  "map extent is not finite");
  return 0;
}
