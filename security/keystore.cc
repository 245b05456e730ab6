#include "security/keystore.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dds/domain_id.h"
#include "dds/security_files.h"

namespace hpp {
namespace fs = std::filesystem;
namespace {

// Runs argv (no shell), returns its exit status and its stdout + stderr.
std::pair<int, std::string> Run(const std::vector<std::string>& argv) {
  int out[2];
  if (::pipe(out) != 0) throw std::runtime_error("keystore: pipe() failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("keystore: fork() failed");
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::dup2(out[1], 2);
    ::close(out[0]);
    ::close(out[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "cannot run %s\n", args[0]);
    ::_exit(127);
  }
  ::close(out[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, text};
}

std::string Openssl(const KeystoreOptions& o, std::vector<std::string> args) {
  args.insert(args.begin(), o.openssl);
  auto [rc, text] = Run(args);
  if (rc != 0) {
    std::string cmd;
    for (const auto& a : args) cmd += (cmd.empty() ? "" : " ") + a;
    throw std::runtime_error("keystore: '" + cmd + "' failed (exit " + std::to_string(rc) + "): " + text);
  }
  return text;
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("keystore: cannot write " + path);
}

std::string Utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      default: out += c;
    }
  }
  return out;
}

// "subject=CN = wt01, O = hpp" style output is avoided: RFC 2253 is what Fast DDS compares with.
std::string SubjectOf(const KeystoreOptions& o, const std::string& cert) {
  std::string s = Openssl(o, {"x509", "-in", cert, "-noout", "-subject", "-nameopt", "RFC2253"});
  const std::string prefix = "subject=";
  if (s.rfind(prefix, 0) == 0) s.erase(0, prefix.size());
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

void Sign(const KeystoreOptions& o, const std::string& xml, const std::string& p7s) {
  const std::string ca = o.dir + "/ca.cert.pem";
  Openssl(o, {"smime", "-sign", "-text", "-in", xml, "-out", p7s, "-signer", ca, "-inkey", o.dir + "/ca.key.pem"});
}

}  // namespace

void KeystoreOptions::Validate() const {
  if (dir.empty()) throw std::invalid_argument("keystore: dir must not be empty");
  if (valid_days < 1 || valid_days > 36500) {
    throw std::invalid_argument("keystore: valid_days must be in 1..36500, got " + std::to_string(valid_days));
  }
}

std::string GovernanceXml() {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << "      <domains><id_range><min>0</min><max>" << kMaxDomainId << "</max></id_range></domains>\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

std::string PermissionsXml(const TopicGrant& g, const std::string& subject_name, const std::string& not_before,
                           const std::string& not_after) {
  std::ostringstream x;
  auto topics = [&x](const char* what, const std::vector<std::string>& list) {
    if (list.empty()) return;
    x << "        <" << what << ">\n          <topics>\n";
    for (const auto& t : list) x << "            <topic>" << XmlEscape(t) << "</topic>\n";
    x << "          </topics>\n          <partitions><partition>*</partition></partitions>\n";
    x << "        </" << what << ">\n";
  };
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << XmlEscape(g.identity) << "\">\n"
    << "      <subject_name>" << XmlEscape(subject_name) << "</subject_name>\n"
    << "      <validity><not_before>" << not_before << "</not_before><not_after>" << not_after
    << "</not_after></validity>\n"
    << "      <allow_rule>\n"
    << "        <domains><id_range><min>0</min><max>" << kMaxDomainId << "</max></id_range></domains>\n";
  topics("publish", g.publish);
  topics("subscribe", g.subscribe);
  x << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

void CheckKeystore(const std::string& dir, const std::vector<TopicGrant>& grants) {
  std::string missing;
  int n = 0;
  for (const std::string& f : {dir + "/ca.cert.pem", dir + "/governance.p7s"}) {
    if (!fs::is_regular_file(f)) missing += (missing.empty() ? "" : ", ") + f;
  }
  for (const TopicGrant& g : grants) {
    const DdsSecurityFiles f = KeystoreIdentity(dir, g.identity);
    if (!fs::is_regular_file(f.identity_certificate) || !fs::is_regular_file(f.private_key) ||
        !fs::is_regular_file(f.permissions)) {
      if (++n <= 8) missing += (missing.empty() ? "identity " : ", identity ") + g.identity;
    }
  }
  if (n > 8) missing += " and " + std::to_string(n - 8) + " more";
  if (!missing.empty()) {
    throw std::invalid_argument("--secure " + dir + ": not a keystore of this scenario (missing: " + missing +
                                "); make one with: hpp_security init " + dir + " --scenario SCENARIO");
  }
}

std::vector<std::string> InitKeystore(const std::vector<TopicGrant>& grants, const KeystoreOptions& o) {
  o.Validate();
  if (fs::exists(o.dir + "/ca.key.pem") || fs::exists(o.dir + "/identities")) {
    if (!o.overwrite) {
      throw std::runtime_error("keystore: " + o.dir + " already holds a keystore (--overwrite replaces it)");
    }
    fs::remove_all(o.dir + "/identities");
    for (const char* f : {"ca.key.pem", "ca.cert.pem", "ca.cert.srl", "governance.xml", "governance.p7s"}) {
      fs::remove(o.dir + "/" + f);
    }
  }
  fs::create_directories(o.dir + "/identities");
  fs::permissions(o.dir, fs::perms::owner_all, fs::perm_options::replace);
  const std::string days = std::to_string(o.valid_days);
  const std::string ca_key = o.dir + "/ca.key.pem", ca_cert = o.dir + "/ca.cert.pem";
  Openssl(o, {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", ca_key});
  Openssl(o, {"req", "-x509", "-new", "-key", ca_key, "-sha256", "-days", days, "-subj", "/O=hpp/CN=hpp-ca", "-out",
              ca_cert});
  WriteFile(o.dir + "/governance.xml", GovernanceXml());
  Sign(o, o.dir + "/governance.xml", o.dir + "/governance.p7s");

  const auto now = std::chrono::system_clock::now();
  const std::string not_before = Utc(now - std::chrono::hours(24));
  const std::string not_after = Utc(now + std::chrono::hours(24) * o.valid_days);
  std::vector<std::string> written;
  for (const TopicGrant& g : grants) {
    const DdsSecurityFiles f = KeystoreIdentity(o.dir, g.identity);
    const std::string id_dir = IdentityDir(o.dir, g.identity);
    fs::create_directories(id_dir);
    Openssl(o, {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", f.private_key});
    const std::string csr = id_dir + "/cert.csr";
    Openssl(o, {"req", "-new", "-key", f.private_key, "-subj", "/O=hpp/CN=" + g.identity, "-out", csr});
    Openssl(o, {"x509", "-req", "-in", csr, "-CA", ca_cert, "-CAkey", ca_key, "-CAcreateserial", "-sha256", "-days",
                days, "-out", f.identity_certificate});
    fs::remove(csr);
    const std::string xml = id_dir + "/permissions.xml";
    WriteFile(xml, PermissionsXml(g, SubjectOf(o, f.identity_certificate), not_before, not_after));
    Sign(o, xml, f.permissions);
    written.push_back(g.identity);
  }
  return written;
}

}  // namespace hpp
