#pragma once
// Loader defects found by scenario_mutation_test and scenario_fuzzer that are not fixed yet (the
// loader, core/config and core/scenario, belongs to others; see the report of issue #7). Both
// harnesses tolerate exactly these outcomes, count them and say so, so that the search goes on
// for new bugs. Set HPP_LOADER_STRICT=1 to treat them as failures (after the fix, delete the
// matching entry here).
//
// 1. A time in seconds too large for the int64 ns SimTime (e.g. duration_s: 1e308, at_s: 1e308,
//    any SimTime::FromSeconds(n.Number(...)) in core/scenario/scenario.cc) escapes as
//    std::invalid_argument "time in seconds out of range: ..." without file, line or field,
//    instead of a located ConfigError.
// 2. A document without any settings (empty, only comments, truncated before the first key)
//    gives "fuzz.yaml: name: required text is missing": the file but no line (the root node has
//    no mark; line 1 would do).
// 3. A map key that is not a scalar ("? [a]\n: 1\n", a YAML complex key) makes ConfigNode's key
//    listing (core/config/config_node.cc: kv.first.as<std::string>() in the unknown-key check
//    and the typo hint) throw YAML::TypedBadConversion<std::string> "yaml-cpp: error at line 1,
//    column 3: bad conversion", which is not a ConfigError and does not name the file. Found by
//    scenario_fuzzer in its first 20 s.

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
  if (LoaderStrict()) return false;
  if (!is_config_error) {
    return what.rfind("time in seconds out of range", 0) == 0 ||
           (what.rfind("yaml-cpp: error at line", 0) == 0 && what.find("bad conversion") != std::string::npos);
  }
  return what.rfind(source + ": ", 0) == 0 && what.find("is missing") != std::string::npos;
}

}  // namespace hpp::fuzz
