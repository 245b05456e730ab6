#include "core/config/config_node.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace hpp {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

// Levenshtein distance, for "did you mean" hints on unknown keys.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string ScalarText(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

}  // namespace

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Range::Describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " +
           FormatNumber(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + FormatNumber(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + FormatNumber(hi);
  return "finite";
}

ConfigNode::ConfigNode(YAML::Node node, std::string path, std::shared_ptr<Shared> shared)
    : node_(std::move(node)), path_(std::move(path)), shared_(std::move(shared)) {}

namespace {
// Every map key must be a plain scalar ("? [a]\n: 1" is valid YAML but no setting name).
// A key given twice in one map is an error too: YAML forbids it, and yaml-cpp would silently
// keep the first value (`duration_s: 40` then `duration_s: 600` ran 40 s).
void CheckKeys(const YAML::Node& n, const std::string& source) {
  if (n.IsMap()) {
    std::unordered_map<std::string, int> seen;  // key -> line (1-based) of its first occurrence
    for (const auto& kv : n) {
      const YAML::Mark m = kv.first.Mark();
      const std::string where = source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
      if (!kv.first.IsScalar()) throw ConfigError(where + ": a key must be a plain name, not a list or map");
      const auto [it, fresh] = seen.emplace(kv.first.Scalar(), m.line + 1);
      if (!fresh) {
        throw ConfigError(where + ": " + kv.first.Scalar() + ": key given twice in one map (first at line " +
                          std::to_string(it->second) + ")");
      }
      CheckKeys(kv.second, source);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) CheckKeys(item, source);
  }
}
}  // namespace

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& source_name) {
  auto shared = std::make_shared<Shared>();
  shared->source = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ConfigError(source_name + ":1:1: expected a map of settings at the top level");
  }
  CheckKeys(root, source_name);
  return ConfigNode(root, "", shared);
}

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, expected a YAML file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    throw ConfigError(path + ": the file has " + std::to_string(size / 1024) + " KiB; a scenario may have at most " +
                      std::to_string(kMaxFileBytes / 1024) +
                      " KiB (every node process parses it; yaml-cpp needs about 70 times its size in memory)");
  }
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream buf;
  buf << in.rdbuf();
  return LoadString(buf.str(), path);
}

std::string ConfigNode::ChildPath(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

std::string ConfigNode::LocationOf(const YAML::Node& n, const std::string& path) const {
  if (shared_->overridden.count(path) != 0) return shared_->source + " (--set " + path + ")";
  // Inside a map or list given by --set (`--set 'record.decimate={a: 5}'`): the marks are those
  // of the override's text, not of the file, so name the override instead.
  for (const auto& o : shared_->overridden) {
    if (path.size() > o.size() && path.compare(0, o.size(), o) == 0 && (path[o.size()] == '.' || path[o.size()] == '[')) {
      return shared_->source + " (--set " + o + ")";
    }
  }
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return shared_->source + ":1";  // no mark: an empty document
  return shared_->source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string ConfigNode::Where(std::string_view key) const {
  if (key.empty()) return LocationOf(node_, path_) + ": " + (path_.empty() ? "(top)" : path_);
  const std::string p = ChildPath(key);
  const YAML::Node n = node_[std::string(key)];
  return LocationOf(n.IsDefined() ? n : node_, p) + ": " + p;
}

void ConfigNode::Fail(std::string_view key, const std::string& what) const {
  std::string hint;
  // A missing key with a near-namesake here is most likely a typo of it: say so.
  if (!key.empty() && node_.IsMap() && !node_[std::string(key)].IsDefined()) {
    for (const auto& kv : node_) {
      const std::string other = kv.first.as<std::string>();
      if (other != key && EditDistance(other, std::string(key)) <= 2) {
        hint = " (this section has '" + other + "' at line " + std::to_string(kv.first.Mark().line + 1) +
               ": a typo?)";
        break;
      }
    }
  }
  throw ConfigError(Where(key) + ": " + what + hint);
}

YAML::Node ConfigNode::Get(std::string_view key) const {
  const std::string p = ChildPath(key);
  shared_->requested.insert(p);
  const YAML::Node n = node_[std::string(key)];
  if (n.IsDefined()) shared_->consumed.insert(p);
  return n;
}

bool ConfigNode::Has(std::string_view key) const {
  return node_[std::string(key)].IsDefined();
}

double ConfigNode::ParseNumber(const YAML::Node& n, const std::string& path) const {
  double v = 0.0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(v)) {
    throw ConfigError(LocationOf(n, path) + ": " + path + ": expected a finite number, got " +
                      ScalarText(n));
  }
  return v;
}

double ConfigNode::Number(std::string_view key, Range range) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "required number is missing (expected " + range.Describe() + ")");
  const double v = ParseNumber(n, ChildPath(key));
  if (!range.Contains(v)) {
    Fail(key, "expected a number " + range.Describe() + ", got " + FormatNumber(v));
  }
  return v;
}

double ConfigNode::Number(std::string_view key, double fallback, Range range) const {
  if (!Has(key)) {
    Get(key);  // record the key as known for unknown-key hints
    return fallback;
  }
  return Number(key, range);
}

std::int64_t ConfigNode::Integer(std::string_view key, std::int64_t lo, std::int64_t hi) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "required integer is missing");
  std::int64_t v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) Fail(key, "expected an integer, got " + ScalarText(n));
  if (v < lo || v > hi) {
    Fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + std::to_string(v));
  }
  return v;
}

std::int64_t ConfigNode::Integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                 std::int64_t hi) const {
  if (!Has(key)) {
    Get(key);
    return fallback;
  }
  return Integer(key, lo, hi);
}

bool ConfigNode::Bool(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "required true/false is missing");
  bool v = false;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) Fail(key, "expected true or false, got " + ScalarText(n));
  return v;
}

bool ConfigNode::Bool(std::string_view key, bool fallback) const {
  if (!Has(key)) {
    Get(key);
    return fallback;
  }
  return Bool(key);
}

std::string ConfigNode::String(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "required text is missing");
  if (!n.IsScalar()) Fail(key, "expected text, got " + ScalarText(n));
  return n.Scalar();
}

std::string ConfigNode::String(std::string_view key, const std::string& fallback) const {
  if (!Has(key)) {
    Get(key);
    return fallback;
  }
  return String(key);
}

namespace {
std::string JoinChoices(const std::vector<std::string>& choices) {
  std::string s;
  for (const auto& c : choices) s += (s.empty() ? "" : ", ") + c;
  return s;
}
}  // namespace

std::string ConfigNode::Choice(std::string_view key, const std::vector<std::string>& choices) const {
  const std::string v = String(key);
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    Fail(key, "expected one of {" + JoinChoices(choices) + "}, got '" + v + "'");
  }
  return v;
}

std::string ConfigNode::Choice(std::string_view key, const std::string& fallback,
                               const std::vector<std::string>& choices) const {
  if (!Has(key)) {
    Get(key);
    return fallback;
  }
  return Choice(key, choices);
}

std::vector<double> ConfigNode::Numbers(std::string_view key, Range range) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "required list of numbers is missing");
  if (!n.IsSequence()) Fail(key, "expected a list of numbers, got " + ScalarText(n));
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = ChildPath(key) + "[" + std::to_string(i) + "]";
    const double v = ParseNumber(n[i], p);
    if (!range.Contains(v)) {
      throw ConfigError(LocationOf(n[i], p) + ": " + p + ": expected a number " +
                        range.Describe() + ", got " + FormatNumber(v));
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> ConfigNode::Strings(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "required list is missing");
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence()) Fail(key, "expected a list of values, got " + ScalarText(n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = ChildPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsScalar()) {
      throw ConfigError(LocationOf(n[i], p) + ": " + p + ": expected a single value, got " + ScalarText(n[i]));
    }
    out.push_back(n[i].Scalar());
  }
  return out;
}

ConfigNode ConfigNode::Child(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "required section is missing");
  if (!n.IsMap()) Fail(key, "expected a section (map of settings), got " + ScalarText(n));
  return ConfigNode(n, ChildPath(key), shared_);
}

std::optional<ConfigNode> ConfigNode::OptionalChild(std::string_view key) const {
  if (!Has(key)) {
    Get(key);
    return std::nullopt;
  }
  return Child(key);
}

std::vector<ConfigNode> ConfigNode::Sequence(std::string_view key) const {
  const YAML::Node n = Get(key);
  std::vector<ConfigNode> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) Fail(key, "expected a list, got " + ScalarText(n));
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = ChildPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      throw ConfigError(LocationOf(n[i], p) + ": " + p + ": expected a map of settings, got " +
                        ScalarText(n[i]));
    }
    out.push_back(ConfigNode(n[i], p, shared_));
  }
  return out;
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

void ConfigNode::FinishAt(const YAML::Node& n, const std::string& path) const {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      const std::string p = path.empty() ? key : path + "." + key;
      if (shared_->consumed.count(p) == 0) {
        // Offer the closest known key at the same level.
        std::string hint;
        std::size_t best = 3;
        const std::string prefix = path.empty() ? "" : path + ".";
        for (const auto& r : shared_->requested) {
          if (r.rfind(prefix, 0) != 0) continue;
          const std::string rest = r.substr(prefix.size());
          if (rest.find('.') != std::string::npos || rest.find('[') != std::string::npos) continue;
          const std::size_t d = EditDistance(rest, key);
          if (d < best) {
            best = d;
            hint = rest;
          }
        }
        throw ConfigError(LocationOf(kv.first, p) + ": " + p + ": unknown key" +
                          (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
      }
      FinishAt(kv.second, p);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (n[i].IsMap()) FinishAt(n[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

void ConfigNode::Finish() const { FinishAt(node_, path_); }

ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  if (this != &other) {
    node_.reset(other.node_);
    path_ = other.path_;
    shared_ = other.shared_;
  }
  return *this;
}

ConfigNode& ConfigNode::operator=(ConfigNode&& other) {
  if (this != &other) {
    node_.reset(other.node_);
    path_ = std::move(other.path_);
    shared_ = std::move(other.shared_);
  }
  return *this;
}

void ConfigNode::ApplyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  const std::string key_path = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  CheckKeys(value, "--set " + assignment);
  // The key path as steps: a key of a map, or an index into a list that exists already
  // (`events[0].at_s`, `a[1][2]`: the paths that error messages print).
  struct Step {
    std::string key;                   // a map key, or
    std::optional<std::size_t> index;  // a list index
  };
  const auto fail = [&](const std::string& what) { throw ConfigError("--set " + assignment + ": " + what); };
  std::vector<Step> steps;
  std::size_t start = 0;
  while (true) {
    const auto dot = key_path.find('.', start);
    const std::string text = key_path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const auto bracket = text.find('[');
    steps.push_back({text.substr(0, bracket), std::nullopt});
    if (steps.back().key.empty()) fail("empty component in key path");
    for (std::size_t i = bracket; i < text.size();) {
      const auto close = text[i] == '[' ? text.find(']', i) : std::string::npos;
      const std::string digits = close == std::string::npos ? "" : text.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) {
        fail("'" + text + "': expected key or key[index] with a non-negative integer index");
      }
      steps.push_back({"", std::stoul(digits)});
      i = close + 1;
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // yaml-cpp nodes are handles: assigning through a chain of operator[] on copies would rebind,
  // so descend with reset() on fresh handles that refer to the same underlying nodes. Missing
  // maps on the way are created; lists are not.
  YAML::Node cur;
  cur.reset(node_);
  std::string walked;  // the path so far, for errors
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    const bool last = i + 1 == steps.size();
    YAML::Node next;
    if (step.index) {
      if (!cur.IsSequence()) fail("'" + walked + "' is not a list");
      if (*step.index >= cur.size()) {
        fail("index " + std::to_string(*step.index) + " out of range: '" + walked + "' has " +
             std::to_string(cur.size()) + " entries");
      }
      if (last) {
        cur[*step.index] = value;
        break;
      }
      next = cur[*step.index];
      walked.append(1, '[').append(std::to_string(*step.index)).append(1, ']');
    } else {
      if (i > 0 && !cur.IsMap()) fail("'" + walked + "' is not a section");
      if (last) {
        cur[step.key] = value;
        break;
      }
      next = cur[step.key];
      if ((!next.IsDefined() || next.IsNull()) && !steps[i + 1].index) {
        cur[step.key] = YAML::Node(YAML::NodeType::Map);
        next = cur[step.key];
      }
      walked += (walked.empty() ? "" : ".") + step.key;
    }
    YAML::Node tmp;
    tmp.reset(next);
    cur.reset(tmp);
  }
  std::string p = path_.empty() ? key_path : path_ + "." + key_path;
  shared_->overridden.insert(p);
}

std::string ConfigNode::Dump() const {
  YAML::Emitter out;
  out << node_;
  return out.c_str();
}

}  // namespace hpp
