#pragma once
// Loader defects found by scenario_mutation_test and scenario_fuzzer. All three found so far are
// fixed (issue #7): (1) times in seconds too large for SimTime are a located ConfigError;
// (2) an empty document reports line 1; (3) a map key that is not a scalar ("? [a]\n: 1") is a
// located ConfigError. The harnesses tolerate the outcomes listed in IsKnownLoaderIssue (none
// now); add an entry here only while a newly found defect waits for its fix. HPP_LOADER_STRICT=1
// treats listed outcomes as failures anyway.

#include <cstdlib>
#include <string>

namespace hpp::fuzz {

inline bool LoaderStrict() {
  const char* v = std::getenv("HPP_LOADER_STRICT");
  return v != nullptr && std::string(v) == "1";
}

// `what` of an exception that is not a ConfigError (is_config_error = false) or of a ConfigError
// without "<source>:<line>".
inline bool IsKnownLoaderIssue(const std::string& what, bool is_config_error, const std::string& source) {
  (void)what;
  (void)is_config_error;
  (void)source;
  return false;  // no known defect at the moment
}

}  // namespace hpp::fuzz
