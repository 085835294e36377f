/**
 * @file security.hpp
 * @brief DDS Security (OMG DDS Security 1.1, Cyclone's builtin plugins) for ffrs participants:
 *        which identity of which keystore a participant uses, the checks of its files before
 *        Cyclone sees them (each error names the file), and the `dds.sec.*` participant QoS
 *        properties that carry them, so every participant of a process can have its own
 *        identity. The loopback / network XML (CYCLONEDDS_URI) is left untouched.
 *
 * Keystore layout (scripts/make_keystore.sh):
 *   KEYSTORE/ca/identity_ca.pem, KEYSTORE/ca/permissions_ca.pem, KEYSTORE/governance.p7s,
 *   KEYSTORE/<identity>/{cert.pem, key.pem, permissions.p7s}.
 * A relative keystore path is taken relative to the process's current working directory.
 */
#pragma once

#include <dds/dds.h>

#include <string>

namespace ffrs::dds {

/// @brief The identity a participant uses; both empty = unsecured (plain DDS).
struct SecurityConfig {
  std::string keystore;  ///< keystore folder (absolute, or relative to the working directory)
  std::string identity;  ///< identity sub-folder: hq, planner, coordinator, shooter, hose, ...
  bool enabled() const { return !keystore.empty() || !identity.empty(); }
};

/// @brief The six files of one identity (absolute paths).
struct SecurityFiles {
  std::string identity_ca;     ///< CA that signs every participant certificate
  std::string permissions_ca;  ///< CA that signs governance and permissions
  std::string governance;      ///< signed governance document (S/MIME)
  std::string certificate;     ///< this participant's X.509 certificate
  std::string private_key;     ///< its private key (PEM, unencrypted)
  std::string permissions;     ///< its signed permissions document (S/MIME)
};

/// @brief Checks a configured pair: both set or both empty, identity made of letters, digits,
/// '_' and '-'. `key` names the setting in the error ("dds.security" or "--identity").
bool validate_security_config(const SecurityConfig& sec, const std::string& key,
                              std::string* error);

/// @brief The file paths of `sec` in the keystore layout above (relative keystore -> absolute).
SecurityFiles security_files(const SecurityConfig& sec);

/// @brief Checks the files with OpenSSL before the participant is created: each can be read
/// and parsed, the certificate is signed by the identity CA and valid now, the key belongs to
/// the certificate, governance and permissions carry a valid signature of the permissions CA,
/// and the permissions grant the certificate's subject. False with a message naming the file.
bool check_security_files(const SecurityFiles& files, std::string* error);

/// @brief Adds the `dds.sec.auth.*` / `dds.sec.access.*` properties (file: URIs) to `qos`, and
/// the `dds.sec.*.library.*` ones naming Cyclone's builtin plugins (default names).
void set_security_qos(dds_qos_t* qos, const SecurityFiles& files);

}  // namespace ffrs::dds
