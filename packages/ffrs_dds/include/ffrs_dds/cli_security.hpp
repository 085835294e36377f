/**
 * @file cli_security.hpp
 * @brief The DDS options shared by the command-line tools (CLI11): --domain, --prefix and the
 *        DDS Security options --keystore DIR --identity NAME (see scripts/make_keystore.sh).
 */
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "ffrs_dds/dds.hpp"

namespace ffrs::dds {

/// @brief Adds --keystore and --identity to `app`, stored in `security` (unsecured when empty).
inline void add_security_options(CLI::App& app, SecurityConfig* security) {
  app.add_option("--keystore", security->keystore,
                 "DDS Security keystore folder (scripts/make_keystore.sh); unsecured without");
  app.add_option("--identity", security->identity, "identity in the keystore (hq, shooter, ...)");
}

/// @brief Adds --domain (0-232) and --prefix (`prefix_help`) to `app`, and the security options
/// when `security` is not null.
inline void add_participant_options(CLI::App& app, int* domain, std::string* prefix,
                                    SecurityConfig* security,
                                    const std::string& prefix_help = "topic prefix after rt/") {
  app.add_option("--domain", *domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--prefix", *prefix, prefix_help);
  if (security) add_security_options(app, security);
}

}  // namespace ffrs::dds
