#pragma once
// The files of one DDS Security identity (Fast DDS builtin plugins: PKI-DH authentication,
// Access-Permissions access control, AES-GCM-GMAC cryptography), and the layout of a keystore
// made by `hpp_security init DIR` (security/keystore.h):
//   DIR/ca.cert.pem                      identity CA = permissions CA (one CA signs everything)
//   DIR/governance.p7s                   signed domain governance (S/MIME)
//   DIR/identities/<name>/cert.pem       identity certificate (subject CN=<name>,O=hpp), signed by the CA
//   DIR/identities/<name>/key.pem        its private key (P-256)
//   DIR/identities/<name>/permissions.p7s  signed permissions of <name>
// <name> is a node name (grid, hppc, wpp, spp, ess, wt01, ...) or "monitor" (reads every
// topic, writes none: tools outside the control loop).

#include <string>

namespace hpp {

struct DdsSecurityFiles {
  std::string identity_ca;
  std::string identity_certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;

  bool enabled() const { return !identity_certificate.empty(); }
};

inline constexpr const char* kMonitorIdentity = "monitor";

inline std::string IdentityDir(const std::string& keystore, const std::string& name) {
  return keystore + "/identities/" + name;
}

inline DdsSecurityFiles KeystoreIdentity(const std::string& keystore, const std::string& name) {
  DdsSecurityFiles f;
  f.identity_ca = keystore + "/ca.cert.pem";
  f.permissions_ca = f.identity_ca;
  f.governance = keystore + "/governance.p7s";
  const std::string id = IdentityDir(keystore, name);
  f.identity_certificate = id + "/cert.pem";
  f.private_key = id + "/key.pem";
  f.permissions = id + "/permissions.p7s";
  return f;
}

}  // namespace hpp
