// hpp_security init DIR --scenario S [--set k=v]... [--days N] [--overwrite]
// Makes the DDS Security keystore of a scenario (security/keystore.h): a CA, one identity per
// node and a monitor identity, the signed governance and per-identity signed permissions
// (security/access_rules.h). `hpp_launch S --secure DIR` then runs every node with its identity.
// Exit codes: 0 done, 2 bad command line or scenario, 3 openssl or file failure.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/scenario/scenario.h"
#include "security/access_rules.h"
#include "security/keystore.h"

int main(int argc, char** argv) {
  CLI::App app{"DDS Security keystore of a scenario: CA, per-node identities, signed governance and permissions",
               "hpp_security"};
  app.require_subcommand(1);
  CLI::App* init = app.add_subcommand("init", "make the keystore DIR for the nodes of --scenario");
  hpp::KeystoreOptions opts;
  std::string scenario_path;
  std::vector<std::string> overrides;
  init->add_option("dir", opts.dir, "keystore folder (created; keep it private: it holds the CA key)")->required();
  init->add_option("--scenario", scenario_path, "scenario YAML (launch/*.yaml): which nodes get an identity")
      ->required()
      ->check(CLI::ExistingFile);
  init->add_option("--set", overrides, hpp::kOverrideHelp);
  init->add_option("--days", opts.valid_days, "validity of certificates and permissions in days")
      ->check(CLI::Range(1, 36500));
  init->add_flag("--overwrite", opts.overwrite, "replace a keystore already in DIR");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<hpp::TopicGrant> grants;
  try {
    grants = hpp::TopicGrants(hpp::LoadScenario(scenario_path, overrides));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_security: %s\n", e.what());
    return 2;
  }
  try {
    const auto ids = hpp::InitKeystore(grants, opts);
    std::printf("hpp_security: keystore %s: CA, governance and %zu identities (", opts.dir.c_str(), ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) std::printf("%s%s", i ? " " : "", ids[i].c_str());
    std::printf(")\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_security: %s\n", e.what());
    return 3;
  }
  return 0;
}
