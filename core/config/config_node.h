#pragma once
// Strict, located access to YAML configuration (scenario files, parameter files).
//
// yaml-cpp does the parsing; this layer adds what a user of a simulation tool needs when a file
// is wrong: every error names the file, the line and column, the dotted field path and what was
// expected ("launch/x.yaml:12:5: grid.inertia_s: expected a number > 0, got -4"). Every key a
// reader does not consume is reported by Finish() as unknown, so a typo never falls back to a
// silent default. Overrides from the command line (`--set grid.inertia_s=5`) are applied to the
// tree before reading and are reported as "(--set)" in messages.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace hpp {

// The help text of --set, the same in every tool that takes it (ConfigNode::ApplyOverride).
inline constexpr const char* kOverrideHelp =
    "override a scenario value, key.path=value or key.list[i].path=value for an entry that exists (repeatable)";

// Raised for every problem in a configuration; what() is one line, ready to print.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Allowed interval of a number. Default: any finite value.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range HalfOpen(double lo, double hi) { return {lo, hi, false, true}; }
  bool Contains(double v) const;
  std::string Describe() const;  // e.g. "> 0", "in [0, 1]"
};

class ConfigNode {
 public:
  // Copies are handles on the same tree. Assignment rebinds the handle: yaml-cpp's own Node
  // assignment would instead write into the tree (sorting a vector of ConfigNodes once turned one
  // event of a scenario into an alias of another).
  ConfigNode(const ConfigNode& other) = default;
  ConfigNode(ConfigNode&& other) = default;
  ConfigNode& operator=(const ConfigNode& other);
  ConfigNode& operator=(ConfigNode&& other);
  ~ConfigNode() = default;

  // Largest file LoadFile reads: every node process parses the scenario, and yaml-cpp took
  // 200 MB and 1.9 s for a 3 MB series here; 1 MiB holds about 80,000 [t, value] pairs.
  static constexpr std::uintmax_t kMaxFileBytes = 1u << 20;
  // Parses a file; syntax errors become ConfigError with file:line:col; a directory, a missing
  // file or one above kMaxFileBytes too (checked before reading).
  static ConfigNode LoadFile(const std::string& path);
  static ConfigNode LoadString(const std::string& text, const std::string& source_name);

  // Applies "a.b.c=value" (value parsed as YAML, so numbers, lists and strings all work). Creates
  // missing intermediate maps. Throws ConfigError on a malformed override.
  void ApplyOverride(const std::string& assignment);

  bool Has(std::string_view key) const;

  // Scalars. The variants without a default make the key required.
  double Number(std::string_view key, Range range = {}) const;
  double Number(std::string_view key, double fallback, Range range = {}) const;
  std::int64_t Integer(std::string_view key, std::int64_t lo, std::int64_t hi) const;
  std::int64_t Integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi) const;
  bool Bool(std::string_view key) const;
  bool Bool(std::string_view key, bool fallback) const;
  std::string String(std::string_view key) const;
  std::string String(std::string_view key, const std::string& fallback) const;
  // A string that must be one of `choices`.
  std::string Choice(std::string_view key, const std::vector<std::string>& choices) const;
  std::string Choice(std::string_view key, const std::string& fallback,
                     const std::vector<std::string>& choices) const;
  std::vector<double> Numbers(std::string_view key, Range range = {}) const;
  // A list of scalars (numbers, words) as written; a single scalar gives a list of one.
  std::vector<std::string> Strings(std::string_view key) const;

  // Nested maps and sequences of maps. Child() of a missing key is an error; OptionalChild()
  // returns nullopt.
  ConfigNode Child(std::string_view key) const;
  std::optional<ConfigNode> OptionalChild(std::string_view key) const;
  std::vector<ConfigNode> Sequence(std::string_view key) const;  // missing key -> empty
  // Keys of this map in file order (marks none consumed).
  std::vector<std::string> Keys() const;

  // Throws for the first key of this map (and, recursively, of every child handed out) that no
  // reader consumed.
  void Finish() const;

  // "file:line:col: path" of this node or of one of its keys, for messages of callers that
  // check cross-field rules ("period_s must be a multiple of base_step_s").
  std::string Where(std::string_view key = {}) const;
  [[noreturn]] void Fail(std::string_view key, const std::string& what) const;

  const std::string& path() const { return path_; }
  // The resolved tree (after overrides), e.g. to write the resolved scenario of a run.
  std::string Dump() const;

 private:
  struct Shared {
    std::string source;                 // file name or a label
    std::set<std::string> overridden;   // dotted paths set by ApplyOverride
    std::set<std::string> consumed;     // dotted paths read by someone
    std::set<std::string> requested;    // dotted paths asked for, present or not
  };
  void FinishAt(const YAML::Node& n, const std::string& path) const;
  ConfigNode(YAML::Node node, std::string path, std::shared_ptr<Shared> shared);
  YAML::Node Get(std::string_view key) const;  // marks consumed; undefined node if missing
  std::string ChildPath(std::string_view key) const;
  std::string LocationOf(const YAML::Node& n, const std::string& path) const;
  double ParseNumber(const YAML::Node& n, const std::string& path) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<Shared> shared_;
};

}  // namespace hpp
