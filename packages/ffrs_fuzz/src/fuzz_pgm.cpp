// Fuzz target: PGM parsing (ffrs::io::load_pgm_grid). The whole input is the image file.
// Invariants: never crashes or throws; a failure has a reason; a success is a grid of the
// header's size with the given resolution and origin; `negate` changes cell values only, never
// whether the image is accepted or its size.
#include <string>

#include "ffrs_io/map_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ffrs::fuzz::scratch_dir() / "image.pgm";
  ffrs::fuzz::write_file(path, data, size);
  const ffrs::Point2 origin{-3.5, 12.25};
  const double resolution = 0.5;
  std::string err_plain, err_neg;
  const auto plain =
      ffrs::io::load_pgm_grid(path.string(), resolution, origin, ffrs::io::kDefaultOccupiedThresh,
                              ffrs::io::kDefaultFreeThresh, false, &err_plain);
  const auto neg =
      ffrs::io::load_pgm_grid(path.string(), resolution, origin, ffrs::io::kDefaultOccupiedThresh,
                              ffrs::io::kDefaultFreeThresh, true, &err_neg);
  FFRS_FUZZ_CHECK(plain.has_value() == neg.has_value(),
                  "negate changed acceptance: " + err_plain + " / " + err_neg);
  ffrs::fuzz::record(plain.has_value());
  if (!plain) {
    FFRS_FUZZ_CHECK(!err_plain.empty() && !err_neg.empty(), "failure without a reason");
    return 0;
  }
  const auto& g = *plain;
  FFRS_FUZZ_CHECK(g.width() > 0 && g.height() > 0, "empty grid accepted");
  FFRS_FUZZ_CHECK(g.cells().size() == static_cast<std::size_t>(g.width()) * g.height(),
                  "cell count != width x height");
  FFRS_FUZZ_CHECK(neg->width() == g.width() && neg->height() == g.height(),
                  "negate changed the size");
  FFRS_FUZZ_CHECK(
      g.resolution() == resolution && g.origin().x == origin.x && g.origin().y == origin.y,
      "resolution or origin not kept");
  return 0;
}
