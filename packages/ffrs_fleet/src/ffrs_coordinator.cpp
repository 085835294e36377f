// ffrs_coordinator: the fleet coordinator component (see coordinator_node.hpp).
#include <cstdio>
#include <string>

#include "ffrs_fleet/coordinator_node.hpp"

int main(int argc, char** argv) {
  ffrs::fleet::CoordinatorConfig cfg;
  std::string config_path, domain, prefix;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--config" || a == "--domain" || a == "--prefix") && i + 1 < argc) {
      (a == "--config" ? config_path : a == "--domain" ? domain : prefix) = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: ffrs_coordinator [--config FILE.yaml] [--domain N] [--prefix P]\n");
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  std::string err;
  if (!config_path.empty() && !ffrs::fleet::load_coordinator_config(config_path, &cfg, &err)) {
    std::fprintf(stderr, "ffrs_coordinator: config error: %s\n", err.c_str());
    return 2;
  }
  std::string overrides;
  if (!domain.empty() || !prefix.empty()) {
    overrides = "dds: {";
    if (!domain.empty()) overrides += "domain_id: " + domain + (prefix.empty() ? "" : ", ");
    if (!prefix.empty()) overrides += "topic_prefix: '" + prefix + "'";
    overrides += "}\n";
  }
  if (!overrides.empty() && !ffrs::fleet::parse_coordinator_config(overrides, &cfg, &err)) {
    std::fprintf(stderr, "ffrs_coordinator: bad command-line value: %s\n", err.c_str());
    return 2;
  }
  ffrs::dds::warn_if_no_config("ffrs_coordinator");
  try {
    ffrs::fleet::CoordinatorNode node(cfg);
    ffrs::dds::stop_on_signals(node.guard());
    return node.run();
  } catch (const ffrs::dds::DdsError& e) {
    std::fprintf(stderr, "ffrs_coordinator: DDS error: %s\n", e.what());
    return 1;
  }
}
