/**
 * @file cli_security.hpp
 * @brief The DDS Security options shared by the command-line tools (CLI11):
 *        --keystore DIR --identity NAME (see scripts/make_keystore.sh).
 */
#pragma once

#include <CLI/CLI.hpp>

#include "ffrs_dds/dds.hpp"

namespace ffrs::dds {

/// @brief Adds --keystore and --identity to `app`, stored in `security` (unsecured when empty).
inline void add_security_options(CLI::App& app, SecurityConfig* security) {
  app.add_option("--keystore", security->keystore,
                 "DDS Security keystore folder (scripts/make_keystore.sh); unsecured without");
  app.add_option("--identity", security->identity, "identity in the keystore (hq, shooter, ...)");
}

}  // namespace ffrs::dds
