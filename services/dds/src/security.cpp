#include "uuv/dds/security.hpp"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <sys/stat.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

namespace uuv::dds {

namespace {

namespace fs = std::filesystem;

struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
using X509Ptr = std::unique_ptr<X509, X509Free>;

void require_readable(const std::string& path, const char* what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw SecurityError("DDS-Security: " + std::string(what) + " " + path +
                        " is missing (create it with: uuv_keys add KEYSTORE IDENTITY)");
  }
  if (!std::ifstream(path).good()) {
    throw SecurityError("DDS-Security: cannot read " + std::string(what) + " " + path);
  }
}

X509Ptr read_certificate(const std::string& path, const char* what) {
  require_readable(path, what);
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr)
    throw SecurityError("DDS-Security: cannot open " + std::string(what) + " " + path);
  X509Ptr cert(PEM_read_X509(f, nullptr, nullptr, nullptr));
  std::fclose(f);
  if (!cert)
    throw SecurityError("DDS-Security: " + std::string(what) + " " + path +
                        " is not a PEM certificate");
  return cert;
}

std::string asn1_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void check_validity(const X509* cert, const std::string& path, const char* what, long long now) {
  std::time_t t = static_cast<std::time_t>(now);
  std::time_t* when = now < 0 ? nullptr : &t;
  const ASN1_TIME* nb = X509_get0_notBefore(cert);
  const ASN1_TIME* na = X509_get0_notAfter(cert);
  if (X509_cmp_time(nb, when) > 0) {
    throw SecurityError("DDS-Security: " + std::string(what) + " " + path +
                        " is not valid yet (valid from " + asn1_text(nb) +
                        "; check the system clock)");
  }
  if (X509_cmp_time(na, when) < 0) {
    throw SecurityError("DDS-Security: " + std::string(what) + " " + path + " expired on " +
                        asn1_text(na) + " (issue a new one: uuv_keys add KEYSTORE IDENTITY)");
  }
}

}  // namespace

SecurityFiles security_files(const std::string& keystore_dir, const std::string& identity) {
  const fs::path ks = fs::absolute(keystore_dir).lexically_normal();
  const fs::path id = ks / "enclaves" / identity;
  return SecurityFiles{(ks / "identity_ca.pem").string(), (ks / "permissions_ca.pem").string(),
                       (ks / "governance.p7s").string(),  (id / "cert.pem").string(),
                       (id / "key.pem").string(),         (id / "permissions.p7s").string()};
}

void check_identity(const SecurityFiles& files, long long now_unix_s) {
  const X509Ptr id_ca = read_certificate(files.identity_ca, "identity CA certificate");
  const X509Ptr perm_ca = read_certificate(files.permissions_ca, "permissions CA certificate");
  const X509Ptr cert = read_certificate(files.certificate, "identity certificate");
  check_validity(id_ca.get(), files.identity_ca, "identity CA certificate", now_unix_s);
  check_validity(perm_ca.get(), files.permissions_ca, "permissions CA certificate", now_unix_s);
  check_validity(cert.get(), files.certificate, "identity certificate", now_unix_s);
  if (X509_cmp(id_ca.get(), perm_ca.get()) == 0 ||
      EVP_PKEY_eq(X509_get0_pubkey(id_ca.get()), X509_get0_pubkey(perm_ca.get())) == 1) {
    throw SecurityError(
        "DDS-Security: " + files.permissions_ca + " is the identity CA (" + files.identity_ca +
        "): use a separate permissions CA (CVE-2023-24010; uuv_keys init makes two)");
  }
  if (X509_verify(cert.get(), X509_get0_pubkey(id_ca.get())) != 1) {
    throw SecurityError("DDS-Security: identity certificate " + files.certificate +
                        " is not signed by the identity CA " + files.identity_ca);
  }
  require_readable(files.private_key, "private key");
  struct stat st {};
  if (::stat(files.private_key.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%o", static_cast<unsigned>(st.st_mode & 0777));
    throw SecurityError("DDS-Security: private key " + files.private_key +
                        " is readable by others (mode " + mode + "): chmod 600 it");
  }
  require_readable(files.governance, "signed governance");
  require_readable(files.permissions, "signed permissions");
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files) {
  const auto uri = [](const std::string& p) { return "file://" + p; };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace uuv::dds
