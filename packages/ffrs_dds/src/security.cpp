#include "ffrs_dds/security.hpp"

#include <dds/security/dds_security_api_defs.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

namespace ffrs::dds {
namespace {

template <typename T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;

/// OpenSSL's last error as text (and clears the queue).
std::string ssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no further detail";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

bool read_file(const std::string& path, std::string* out, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    *error = "cannot read '" + path + "': " + std::strerror(errno);
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  *out = ss.str();
  if (out->empty()) {
    *error = "'" + path + "' is empty";
    return false;
  }
  return true;
}

BioPtr mem_bio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

X509Ptr load_cert(const std::string& path, std::string* error) {
  std::string text;
  if (!read_file(path, &text, error)) return nullptr;
  BioPtr b = mem_bio(text);
  X509Ptr c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) *error = "'" + path + "' is not a PEM X.509 certificate (" + ssl_reason() + ")";
  return c;
}

/// Sorted "K=V" components of a distinguished name, for order-insensitive comparison.
std::vector<std::string> name_parts(const std::string& dn) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : dn + ",") {
    if (ch == ',') {
      const auto b = cur.find_first_not_of(' ');
      const auto e = cur.find_last_not_of(' ');
      if (b != std::string::npos) {
        std::string p = cur.substr(b, e - b + 1);
        const auto eq = p.find('=');
        if (eq != std::string::npos) {  // trim around '='
          std::string k = p.substr(0, eq), v = p.substr(eq + 1);
          while (!k.empty() && k.back() == ' ') k.pop_back();
          while (!v.empty() && v.front() == ' ') v.erase(0, 1);
          p = k + "=" + v;
        }
        parts.push_back(p);
      }
      cur.clear();
    } else {
      cur += ch;
    }
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::string subject_of(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

/// Verifies an S/MIME document signed by `ca`; the signed text (MIME header stripped) in `content`.
bool verify_smime(const std::string& path, X509* ca, const std::string& ca_path,
                  std::string* content, std::string* error) {
  std::string text;
  if (!read_file(path, &text, error)) return false;
  BioPtr in = mem_bio(text);
  BIO* detached = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &detached));
  BioPtr detached_owner(detached);
  if (!p7) {
    *error = "'" + path + "' is not an S/MIME signed document (" + ssl_reason() + ")";
    return false;
  }
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), detached, out.get(), PKCS7_TEXT) != 1) {
    *error = "'" + path + "': signature does not verify against the permissions CA '" + ca_path +
             "' (tampered or signed by another CA: " + ssl_reason() + ")";
    return false;
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  content->assign(data, static_cast<size_t>(n));
  return true;
}

/// Every <subject_name> of a permissions document.
std::vector<std::string> grant_subjects(const std::string& xml) {
  std::vector<std::string> out;
  const std::string open = "<subject_name>", close = "</subject_name>";
  for (size_t p = xml.find(open); p != std::string::npos; p = xml.find(open, p + 1)) {
    const size_t b = p + open.size();
    const size_t e = xml.find(close, b);
    if (e == std::string::npos) break;
    out.push_back(xml.substr(b, e - b));
  }
  return out;
}

bool name_ok(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

}  // namespace

bool validate_security_config(const SecurityConfig& sec, const std::string& key,
                              std::string* error) {
  if (!sec.enabled()) return true;
  if (sec.keystore.empty()) {
    *error = "key '" + key + ".keystore': needed when an identity is given";
    return false;
  }
  if (!name_ok(sec.identity)) {
    *error = "key '" + key +
             ".identity': a keystore identity name (letters, digits, '_', '-'), got '" +
             sec.identity + "'";
    return false;
  }
  return true;
}

SecurityFiles security_files(const SecurityConfig& sec) {
  std::string dir = sec.keystore;
  if (!dir.empty() && dir[0] != '/') {
    char cwd[PATH_MAX];
    if (getcwd(cwd, sizeof cwd)) dir = std::string(cwd) + "/" + dir;
  }
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const std::string id = dir + "/" + sec.identity + "/";
  return {dir + "/ca/identity_ca.pem",
          dir + "/ca/permissions_ca.pem",
          dir + "/governance.p7s",
          id + "cert.pem",
          id + "key.pem",
          id + "permissions.p7s"};
}

bool check_security_files(const SecurityFiles& f, std::string* error) {
  ERR_clear_error();
  const X509Ptr id_ca = load_cert(f.identity_ca, error);
  if (!id_ca) return false;
  const X509Ptr perm_ca = load_cert(f.permissions_ca, error);
  if (!perm_ca) return false;
  const X509Ptr cert = load_cert(f.certificate, error);
  if (!cert) return false;
  KeyPtr ca_key(X509_get_pubkey(id_ca.get()));
  if (!ca_key || X509_verify(cert.get(), ca_key.get()) != 1) {
    *error = "certificate '" + f.certificate + "' is not signed by the identity CA '" +
             f.identity_ca + "'";
    ERR_clear_error();
    return false;
  }
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) >= 0 ||
      X509_cmp_current_time(X509_get0_notAfter(cert.get())) <= 0) {
    *error = "certificate '" + f.certificate + "' is not valid now (expired or not yet valid)";
    return false;
  }
  std::string key_text;
  if (!read_file(f.private_key, &key_text, error)) return false;
  {
    BioPtr b = mem_bio(key_text);
    KeyPtr key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!key) {
      *error =
          "'" + f.private_key + "' is not an unencrypted PEM private key (" + ssl_reason() + ")";
      return false;
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      *error = "private key '" + f.private_key + "' does not belong to certificate '" +
               f.certificate + "'";
      ERR_clear_error();
      return false;
    }
  }
  std::string governance, permissions;
  if (!verify_smime(f.governance, perm_ca.get(), f.permissions_ca, &governance, error))
    return false;
  if (!verify_smime(f.permissions, perm_ca.get(), f.permissions_ca, &permissions, error))
    return false;
  const std::string subject = subject_of(cert.get());
  const auto want = name_parts(subject);
  const auto grants = grant_subjects(permissions);
  if (std::none_of(grants.begin(), grants.end(),
                   [&](const std::string& g) { return name_parts(g) == want; })) {
    *error = "permissions '" + f.permissions + "' grant nothing to the certificate's subject '" +
             subject + "' ('" + f.certificate + "')";
    return false;
  }
  return true;
}

void set_security_qos(dds_qos_t* qos, const SecurityFiles& f) {
  const std::pair<const char*, const std::string*> props[] = {
      {DDS_SEC_PROP_AUTH_IDENTITY_CA, &f.identity_ca},
      {DDS_SEC_PROP_AUTH_IDENTITY_CERT, &f.certificate},
      {DDS_SEC_PROP_AUTH_PRIV_KEY, &f.private_key},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, &f.permissions_ca},
      {DDS_SEC_PROP_ACCESS_GOVERNANCE, &f.governance},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS, &f.permissions}};
  for (const auto& [name, path] : props) dds_qset_prop(qos, name, ("file:" + *path).c_str());
  // With security in the QoS, Cyclone wants the plugins named too: its builtin ones, by the
  // default names of its XML configuration (found on the library path of libddsc).
  const char* plugins[][2] = {{DDS_SEC_PROP_AUTH_LIBRARY_PATH, "dds_security_auth"},
                              {DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication"},
                              {DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication"},
                              {DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, "dds_security_crypto"},
                              {DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto"},
                              {DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto"},
                              {DDS_SEC_PROP_ACCESS_LIBRARY_PATH, "dds_security_ac"},
                              {DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control"},
                              {DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control"}};
  for (const auto& kv : plugins) dds_qset_prop(qos, kv[0], kv[1]);
}

}  // namespace ffrs::dds
