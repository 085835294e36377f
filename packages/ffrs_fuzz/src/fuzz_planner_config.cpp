// Fuzz target: the planner component's YAML configuration (ffrs::dds::parse_planner_config).
// The input is the YAML text. Invariants: never crashes, hangs or throws; a failure has a
// reason; an accepted configuration has planner parameters that pass ffrs::validate.
#include <string>

#include "ffrs_dds/planner_config.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ffrs::dds::PlannerNodeConfig cfg;
  std::string err;
  const bool ok = ffrs::dds::parse_planner_config(text, &cfg, &err);
  ffrs::fuzz::record(ok);
  if (!ok) {
    FFRS_FUZZ_CHECK(!err.empty(), "failure without a reason");
    return 0;
  }
  std::string perr;
  FFRS_FUZZ_CHECK(ffrs::validate(cfg.planner, &perr), "accepted invalid planner params: " + perr);
  FFRS_FUZZ_CHECK(cfg.map_limits.max_cells > 0, "non-positive map_limits.max_cells accepted");
  FFRS_FUZZ_CHECK(cfg.domain_id >= 0 && cfg.domain_id <= 232, "domain id out of range accepted");
  return 0;
}
