// ffrs_fastdds_client: sends a map and a planning request to the ffrs planner, or a mission to
// the fleet coordinator (--mission), over Fast DDS as a ROS 2 node would, and prints the answer.
// See --help.
#include <iostream>
#include <string>

#include "ffrs_fastdds_client/client.hpp"

int main(int argc, char** argv) {
  namespace fc = ffrs::fastdds_client;
  std::string error;
  const auto options = fc::parse_args(argc, argv, &error);
  if (!options) {
    std::cerr << "error: " << error << "\n\n" << fc::usage();
    return fc::kExitUsage;
  }
  if (options->help) {
    std::cout << fc::usage();
    return fc::kExitOk;
  }
  if (options->map_server_s > 0) return fc::run_map_server(*options, std::cout, std::cerr);
  return options->mission ? fc::run_mission(*options, std::cout, std::cerr)
                          : fc::run_client(*options, std::cout, std::cerr);
}
