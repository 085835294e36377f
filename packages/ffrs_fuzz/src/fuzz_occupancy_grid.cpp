// Fuzz target: OccupancyGrid -> GridMap (ffrs::dds::grid_from_msg), the validation of every
// incoming map. The message is built from the fuzz bytes with arbitrary width, height,
// resolution (NaN, Inf, negative), origin pose and data length, often mismatched with
// width x height, and arbitrary cell values; the map limits are fuzzed too.
// Invariants: never crashes; a failure has a reason; an accepted map has exactly width x height
// cells, within the limit, each blocked exactly when the value is -1 or >= the threshold, and
// survives grid_to_msg -> grid_from_msg unchanged.
#include <cmath>
#include <string>
#include <vector>

#include "ffrs_dds/convert.hpp"
#include "fuzz_common.hpp"

namespace {

geometry_msgs_msg_dds__Pose_ fuzz_origin(ffrs::fuzz::ByteReader& in) {
  geometry_msgs_msg_dds__Pose_ p{};
  p.position.x = in.interesting_double(-1e4, 1e4);
  p.position.y = in.interesting_double(-1e4, 1e4);
  p.position.z = in.boolean() ? 0.0 : in.interesting_double(-10, 10);
  if (in.boolean()) {  // identity or a yaw rotation (mostly)
    const double yaw = in.boolean() ? 0.0 : in.fraction(-4, 4);
    p.orientation.z = std::sin(0.5 * yaw);
    p.orientation.w = std::cos(0.5 * yaw);
  } else {
    p.orientation.x = in.interesting_double(-1, 1);
    p.orientation.y = in.interesting_double(-1, 1);
    p.orientation.z = in.interesting_double(-1, 1);
    p.orientation.w = in.interesting_double(-1, 1);
  }
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ffrs::fuzz::ByteReader in(data, size);
  ffrs::dds::MapLimits limits;
  if (in.boolean()) limits.max_cells = in.range(-1, 1 << 20);
  limits.occupied_threshold = static_cast<int>(in.range(-2, 102));

  nav_msgs_msg_dds__OccupancyGrid_ msg{};
  std::string frame = in.string(16);
  msg.header.frame_id = frame.data();
  // Small sizes mostly (so that consistent maps occur), any 32-bit value sometimes.
  const bool small = in.byte() % 4 != 0;
  msg.info.width = small ? static_cast<uint32_t>(in.range(0, 40)) : in.raw<uint32_t>();
  msg.info.height = small ? static_cast<uint32_t>(in.range(0, 40)) : in.raw<uint32_t>();
  switch (in.byte() % 4) {
    case 0:
      msg.info.resolution = in.raw<float>();
      break;
    case 1:
      msg.info.resolution = static_cast<float>(in.interesting_double(-1, 5));
      break;
    default:
      msg.info.resolution = static_cast<float>(in.fraction(0.01, 5.0));
      break;
  }
  msg.info.origin = fuzz_origin(in);
  // Data length: width x height (when small enough), or anything up to 4096.
  const std::uint64_t wh = std::uint64_t{msg.info.width} * msg.info.height;
  const bool exact = in.boolean() && wh <= 4096;
  const std::size_t n =
      exact ? static_cast<std::size_t>(wh) : static_cast<std::size_t>(in.range(0, 4096));
  std::vector<std::int8_t> cells(n, 0);
  const int mode = in.byte() % 3;  // 0: all free, 1: values -1/0/100, 2: raw bytes
  for (auto& c : cells) {
    if (mode == 1) c = static_cast<std::int8_t>(in.byte() % 3 == 0 ? -1 : (in.boolean() ? 100 : 0));
    if (mode == 2) c = static_cast<std::int8_t>(in.byte());
  }
  msg.data._buffer = cells.empty() && in.boolean() ? nullptr : cells.data();
  msg.data._length = msg.data._maximum = static_cast<uint32_t>(n);

  std::string err;
  const auto g = ffrs::dds::grid_from_msg(msg, limits, &err);
  ffrs::fuzz::record(g.has_value());
  if (!g) {
    FFRS_FUZZ_CHECK(!err.empty(), "rejected map without a reason");
    return 0;
  }
  FFRS_FUZZ_CHECK(wh == n, "map accepted with data length " + std::to_string(n) +
                               " != width x height " + std::to_string(wh));
  FFRS_FUZZ_CHECK(static_cast<std::int64_t>(wh) <= limits.max_cells, "map over the limit accepted");
  FFRS_FUZZ_CHECK(g->width() == static_cast<int>(msg.info.width) &&
                      g->height() == static_cast<int>(msg.info.height),
                  "size changed");
  FFRS_FUZZ_CHECK(std::isfinite(g->resolution()) && g->resolution() > 0, "bad resolution kept");
  FFRS_FUZZ_CHECK(std::isfinite(g->origin().x) && std::isfinite(g->origin().y),
                  "non-finite origin kept");
  for (std::size_t k = 0; k < n; ++k) {
    const int v = cells[k];
    FFRS_FUZZ_CHECK(v >= -1 && v <= 100, "cell value outside -1..100 accepted");
    const bool blocked = v < 0 || v >= limits.occupied_threshold;
    FFRS_FUZZ_CHECK((g->cells()[k] != 0) == blocked, "cell " + std::to_string(k) + " misread");
  }
  // Round trip through the outgoing conversion.
  std::vector<std::int8_t> storage;
  nav_msgs_msg_dds__OccupancyGrid_ back{};
  ffrs::dds::grid_to_msg(*g, frame, &storage, &back);
  ffrs::dds::MapLimits lim2 = limits;
  lim2.occupied_threshold = 65;
  std::string err2;
  const auto g2 = ffrs::dds::grid_from_msg(back, lim2, &err2);
  FFRS_FUZZ_CHECK(g2.has_value(), "round trip rejected: " + err2);
  FFRS_FUZZ_CHECK(g2->width() == g->width() && g2->height() == g->height() &&
                      g2->cells() == g->cells() && g2->origin().x == g->origin().x &&
                      g2->origin().y == g->origin().y,
                  "round trip changed the map");
  return 0;
}
