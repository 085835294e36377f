#include <gtest/gtest.h>

#include <string>

#include "ffrs_io/vehicle_profile.hpp"

namespace {

using ffrs::io::load_vehicle_profile;
using ffrs::io::parse_vehicle_profile;
using ffrs::io::VehicleProfile;

std::string profile_path(const std::string& name) {
  return std::string(FFRS_IO_PROFILE_DIR) + "/" + name + ".yaml";
}

TEST(VehicleProfile, ShippedProfilesLoadAndDiffer) {
  VehicleProfile shooter, hose, truck;
  std::string err;
  ASSERT_TRUE(load_vehicle_profile(profile_path("water_shooter"), &shooter, &err)) << err;
  ASSERT_TRUE(load_vehicle_profile(profile_path("hose_extension"), &hose, &err)) << err;
  ASSERT_TRUE(load_vehicle_profile(profile_path("haul_truck"), &truck, &err)) << err;
  EXPECT_EQ(shooter.name, "water_shooter");
  EXPECT_EQ(hose.name, "hose_extension");
  EXPECT_EQ(truck.name, "haul_truck");
  EXPECT_DOUBLE_EQ(shooter.params.robot.kappa_max, 0.2);
  EXPECT_DOUBLE_EQ(hose.params.robot.kappa_max, 0.2);
  // The truck: about 11 m x 3.4 m with a 9 m minimum turning radius.
  EXPECT_NEAR(1.0 / truck.params.robot.kappa_max, 9.0, 0.01);
  EXPECT_DOUBLE_EQ(truck.params.robot.footprint.length, 11.0);
  EXPECT_DOUBLE_EQ(truck.params.robot.footprint.width, 3.4);
  EXPECT_GT(truck.params.search.step, shooter.params.search.step);
  EXPECT_EQ(truck.params.smoother.mode, ffrs::SmootherMode::kProposed);
}

// The benchmark-only profiles of config/bench load, and keep their finer search settings.
TEST(VehicleProfile, BenchmarkProfilesLoad) {
  VehicleProfile near, thorough;
  std::string err;
  ASSERT_TRUE(load_vehicle_profile(profile_path("../bench/near_optimal"), &near, &err)) << err;
  ASSERT_TRUE(load_vehicle_profile(profile_path("../bench/thorough"), &thorough, &err)) << err;
  EXPECT_EQ(near.name, "near_optimal");
  EXPECT_EQ(thorough.name, "thorough");
  EXPECT_DOUBLE_EQ(near.params.search.heuristic_weight, 1.0);
  EXPECT_DOUBLE_EQ(thorough.params.search.heuristic_weight, 1.0);
  EXPECT_EQ(thorough.params.search.heading_bins, 144);
  EXPECT_DOUBLE_EQ(thorough.params.search.xy_resolution, 0.5);
  EXPECT_DOUBLE_EQ(thorough.params.search.time_budget, 30.0);
  EXPECT_LT(thorough.params.search.step, near.params.search.step);
  VehicleProfile shorter;
  ASSERT_TRUE(load_vehicle_profile(profile_path("../bench/short_detours"), &shorter, &err)) << err;
  EXPECT_TRUE(shorter.params.clearance_compare);
  EXPECT_FALSE(ffrs::PlannerParams{}.clearance_compare);
  EXPECT_DOUBLE_EQ(shorter.params.search.clearance_weight, 1.0);
  EXPECT_DOUBLE_EQ(shorter.params.clearance_compare_density, 40.0);
  EXPECT_DOUBLE_EQ(ffrs::PlannerParams{}.clearance_compare_density, 0.0);
  VehicleProfile band;
  ASSERT_TRUE(load_vehicle_profile(profile_path("../bench/tight_band"), &band, &err)) << err;
  EXPECT_DOUBLE_EQ(band.params.search.clearance_weight, 1.0);
  EXPECT_DOUBLE_EQ(band.params.search.clearance_tight, 0.6);
  EXPECT_DOUBLE_EQ(band.params.search.clearance_tight_weight, 10.0);
  EXPECT_DOUBLE_EQ(ffrs::PlannerParams{}.search.clearance_tight_weight, 0.0);
  VehicleProfile light;
  ASSERT_TRUE(load_vehicle_profile(profile_path("../bench/light_band"), &light, &err)) << err;
  EXPECT_EQ(light.name, "light_band");
  EXPECT_DOUBLE_EQ(light.params.search.clearance_weight, 0.5);
  EXPECT_DOUBLE_EQ(light.params.search.clearance_tight, 0.5);
  EXPECT_DOUBLE_EQ(light.params.search.clearance_tight_weight, 10.0);
}

TEST(VehicleProfile, ClearanceCompareKeysAreRead) {
  VehicleProfile v;
  std::string err;
  ASSERT_TRUE(
      parse_vehicle_profile("planner: {clearance_compare: true, clearance_compare_gain: "
                            "0.05, clearance_compare_time: 2, clearance_compare_max: 0.3, "
                            "clearance_compare_density: 40}\n",
                            &v, &err))
      << err;
  EXPECT_TRUE(v.params.clearance_compare);
  EXPECT_DOUBLE_EQ(v.params.clearance_compare_gain, 0.05);
  EXPECT_DOUBLE_EQ(v.params.clearance_compare_time, 2.0);
  EXPECT_DOUBLE_EQ(v.params.clearance_compare_max, 0.3);
  EXPECT_DOUBLE_EQ(v.params.clearance_compare_density, 40.0);
  EXPECT_FALSE(parse_vehicle_profile("planner: {clearance_compare_time: -1}\n", &v, &err));
  EXPECT_NE(err.find("clearance_compare_time"), std::string::npos) << err;
}

TEST(VehicleProfile, ClearanceTightKeysAreReadAndRangeChecked) {
  VehicleProfile v;
  std::string err;
  ASSERT_TRUE(parse_vehicle_profile(
      "planner: {search: {clearance_tight: 0.6, clearance_tight_weight: 10}}\n", &v, &err))
      << err;
  EXPECT_DOUBLE_EQ(v.params.search.clearance_tight, 0.6);
  EXPECT_DOUBLE_EQ(v.params.search.clearance_tight_weight, 10.0);
  EXPECT_FALSE(parse_vehicle_profile("planner: {search: {clearance_tight: 1.6}}\n", &v, &err));
  EXPECT_NE(err.find("clearance_tight"), std::string::npos) << err;
}

TEST(VehicleProfile, OmittedKeysKeepTheStartingValues) {
  VehicleProfile v;
  v.params.search.heading_bins = 48;
  std::string err;
  ASSERT_TRUE(parse_vehicle_profile("name: x\nrobot: {width: 2.5}\n", &v, &err)) << err;
  EXPECT_EQ(v.name, "x");
  EXPECT_DOUBLE_EQ(v.params.robot.footprint.width, 2.5);
  EXPECT_EQ(v.params.search.heading_bins, 48);
  EXPECT_DOUBLE_EQ(v.params.robot.footprint.length, ffrs::PlannerParams{}.robot.footprint.length);
}

TEST(VehicleProfile, GrazeRepairKeysAreReadAndRangeChecked) {
  VehicleProfile v;
  std::string err;
  ASSERT_TRUE(parse_vehicle_profile(
      "planner: {repair_margin: 0.8, repair_window: 20, repair_end_zone: 3, repair_extra: 0.3, "
      "repair_time: 0.25, repair_time_max: 0.05}\n",
      &v, &err))
      << err;
  EXPECT_DOUBLE_EQ(v.params.repair_margin, 0.8);
  EXPECT_DOUBLE_EQ(v.params.repair_window, 20.0);
  EXPECT_DOUBLE_EQ(v.params.repair_end_zone, 3.0);
  EXPECT_DOUBLE_EQ(v.params.repair_extra, 0.3);
  EXPECT_DOUBLE_EQ(v.params.repair_time, 0.25);
  EXPECT_DOUBLE_EQ(v.params.repair_time_max, 0.05);
  EXPECT_FALSE(parse_vehicle_profile("planner: {repair_margin: -1}\n", &v, &err));
  EXPECT_NE(err.find("repair_margin"), std::string::npos) << err;
}

TEST(VehicleProfile, ShortcutKeysAreReadAndRangeChecked) {
  VehicleProfile v;
  std::string err;
  ASSERT_TRUE(parse_vehicle_profile(
      "planner: {search: {shortcut_passes: 5, shortcut_gentle_factor: 1.5}}\n", &v, &err))
      << err;
  EXPECT_EQ(v.params.search.shortcut_passes, 5);
  EXPECT_DOUBLE_EQ(v.params.search.shortcut_gentle_factor, 1.5);
  // A gentle factor of 1 or less means the search radius only; it is allowed.
  ASSERT_TRUE(parse_vehicle_profile("planner: {search: {shortcut_gentle_factor: 0}}\n", &v, &err))
      << err;
  EXPECT_DOUBLE_EQ(v.params.search.shortcut_gentle_factor, 0.0);
  for (const char* bad : {"planner: {search: {shortcut_passes: 0}}\n",
                          "planner: {search: {shortcut_passes: 11}}\n"}) {
    EXPECT_FALSE(parse_vehicle_profile(bad, &v, &err)) << bad;
    EXPECT_NE(err.find("planner.search.shortcut_passes"), std::string::npos) << err;
  }
  for (const char* bad : {"planner: {search: {shortcut_gentle_factor: -0.5}}\n",
                          "planner: {search: {shortcut_gentle_factor: 10.5}}\n",
                          "planner: {search: {shortcut_gentle_factor: .nan}}\n"}) {
    EXPECT_FALSE(parse_vehicle_profile(bad, &v, &err)) << bad;
    EXPECT_NE(err.find("planner.search.shortcut_gentle_factor"), std::string::npos) << err;
  }
  // A rejected profile leaves the last accepted values.
  EXPECT_DOUBLE_EQ(v.params.search.shortcut_gentle_factor, 0.0);
}

TEST(VehicleProfile, HeuristicCellIsReadAndRangeChecked) {
  VehicleProfile v;
  std::string err;
  EXPECT_DOUBLE_EQ(v.params.search.heuristic_cell, 1.0);
  ASSERT_TRUE(parse_vehicle_profile("planner: {search: {heuristic_cell: 0.5}}\n", &v, &err)) << err;
  EXPECT_DOUBLE_EQ(v.params.search.heuristic_cell, 0.5);
  for (const char* bad :
       {"planner: {search: {heuristic_cell: -1}}\n", "planner: {search: {heuristic_cell: 11}}\n"}) {
    EXPECT_FALSE(parse_vehicle_profile(bad, &v, &err)) << bad;
    EXPECT_NE(err.find("planner.search.heuristic_cell"), std::string::npos) << err;
  }
  EXPECT_DOUBLE_EQ(v.params.search.heuristic_cell, 0.5);
}

TEST(VehicleProfile, TightHeadingBinsIsReadAndRangeChecked) {
  VehicleProfile v;
  std::string err;
  EXPECT_EQ(v.params.tight_heading_bins, 0);
  ASSERT_TRUE(parse_vehicle_profile("planner: {tight_heading_bins: 144}\n", &v, &err)) << err;
  EXPECT_EQ(v.params.tight_heading_bins, 144);
  for (const char* bad :
       {"planner: {tight_heading_bins: 4}\n", "planner: {tight_heading_bins: 5000}\n"}) {
    EXPECT_FALSE(parse_vehicle_profile(bad, &v, &err)) << bad;
    EXPECT_NE(err.find("tight_heading_bins"), std::string::npos) << err;
  }
  EXPECT_EQ(v.params.tight_heading_bins, 144);
}

TEST(VehicleProfile, ErrorsNameTheKeyAndLeaveTheProfileUnchanged) {
  VehicleProfile v;
  v.name = "before";
  std::string err;
  EXPECT_FALSE(parse_vehicle_profile("robot: {lenght: 3}\n", &v, &err));
  EXPECT_NE(err.find("unknown key 'robot.lenght'"), std::string::npos) << err;
  EXPECT_FALSE(parse_vehicle_profile("name: y\nplanner: {search: {step: abc}}\n", &v, &err));
  EXPECT_NE(err.find("planner.search.step"), std::string::npos) << err;
  EXPECT_FALSE(parse_vehicle_profile("name: y\nrobot: {kappa_max: -1}\n", &v, &err));
  EXPECT_NE(err.find("robot.kappa_max"), std::string::npos) << err;
  EXPECT_FALSE(parse_vehicle_profile("planner: {smoother: {mode: fancy}}\n", &v, &err));
  EXPECT_NE(err.find("planner.smoother.mode"), std::string::npos) << err;
  EXPECT_FALSE(parse_vehicle_profile("robot: [1, 2\n", &v, &err));
  EXPECT_NE(err.find("YAML syntax"), std::string::npos) << err;
  EXPECT_EQ(v.name, "before");
  EXPECT_FALSE(load_vehicle_profile("/nonexistent/profile.yaml", &v, &err));
  EXPECT_NE(err.find("/nonexistent/profile.yaml"), std::string::npos) << err;
}

}  // namespace
