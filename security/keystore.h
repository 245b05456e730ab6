#pragma once
// A DDS Security keystore for one scenario (issue #15; SROS2's keystore is the model): a CA
// that is both identity CA and permissions CA, one identity per node (a P-256 key and a
// certificate signed by the CA, subject CN=<name>,O=hpp), a governance document and one
// permissions document per identity, both S/MIME-signed by the CA. Layout: dds/security_files.h.
//
// Governance (one domain rule for domains 0..232): unauthenticated participants are refused,
// join access control on; discovery, liveliness and every topic's metadata and data are
// encrypted (AES-GCM, which also authenticates), RTPS messages signed; read and write access
// control on every topic ("*"). Permissions: the grants of security/access_rules.h for any
// partition, default DENY, valid from a day before creation for `valid_days`.
//
// The keys, certificates and signatures are made by the openssl command-line tool (Debian's
// openssl package); the private key of the CA stays in DIR/ca.key.pem: keep DIR private.

#include <string>
#include <vector>

#include "security/access_rules.h"

namespace hpp {

struct KeystoreOptions {
  std::string dir;
  int valid_days = 3650;
  bool overwrite = false;          // replace an existing keystore in dir (else refused)
  std::string openssl = "openssl";  // the command (PATH lookup)

  void Validate() const;  // std::invalid_argument naming the field
};

// Writes the keystore; throws std::runtime_error naming the failing openssl command (with its
// output) or file. Returns the identities written.
std::vector<std::string> InitKeystore(const std::vector<TopicGrant>& grants, const KeystoreOptions& options);

// Every identity of `grants` has its files in the keystore `dir` (a keystore of this scenario);
// throws std::invalid_argument naming the keystore and the missing identities or files.
void CheckKeystore(const std::string& dir, const std::vector<TopicGrant>& grants);

// The documents before signing (also for tests).
std::string GovernanceXml();
std::string PermissionsXml(const TopicGrant& grant, const std::string& subject_name, const std::string& not_before,
                           const std::string& not_after);

}  // namespace hpp
