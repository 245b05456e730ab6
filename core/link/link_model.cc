#include "core/link/link_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/link/counter_random.h"

namespace hpp {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::int64_t ParseNs(const std::string& field, bool seconds, const std::string& where) {
  try {
    std::size_t used = 0;
    if (seconds) {
      const double v = std::stod(field, &used);
      if (used != field.size()) throw std::invalid_argument("trailing");
      return SimTime::FromSeconds(v).ns();
    }
    const long long v = std::stoll(field, &used);
    if (used != field.size()) throw std::invalid_argument("trailing");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(where + ": not a number: '" + field + "'");
  }
}

}  // namespace

void LinkModelParams::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("LinkModelParams: " + what); };
  if (delay_ns < 0) fail("delay_ns must be >= 0, got " + std::to_string(delay_ns));
  if (delay_kind == DelayKind::kUniform) {
    if (min_delay_ns < 0) fail("min_delay_ns must be >= 0, got " + std::to_string(min_delay_ns));
    if (max_delay_ns < min_delay_ns) {
      fail("max_delay_ns must be >= min_delay_ns (" + std::to_string(min_delay_ns) + "), got " +
           std::to_string(max_delay_ns));
    }
  }
  if (delay_kind == DelayKind::kTrace) {
    if (trace.empty()) fail("trace must not be empty for a trace delay");
    for (std::size_t i = 0; i < trace.size(); ++i) {
      if (trace[i].delay_ns < 0) {
        fail("trace delay_ns must be >= 0, got " + std::to_string(trace[i].delay_ns) + " at row " +
             std::to_string(i));
      }
      if (i > 0 && trace[i].stamp_ns <= trace[i - 1].stamp_ns) {
        fail("trace stamp_ns must increase, got " + std::to_string(trace[i].stamp_ns) + " at row " +
             std::to_string(i));
      }
    }
  }
  if (!(loss_probability >= 0.0 && loss_probability <= 1.0)) {
    std::ostringstream os;
    os << "loss_probability must be in [0, 1], got " << loss_probability;
    fail(os.str());
  }
  for (const auto& w : outages) {
    if (w.end_ns <= w.start_ns) {
      fail("outage end_ns must be > start_ns (" + std::to_string(w.start_ns) + "), got " +
           std::to_string(w.end_ns));
    }
  }
}

std::vector<DelayTracePoint> LoadDelayTrace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open delay trace");
  std::string line;
  int line_no = 0;
  bool seconds = false;
  bool have_header = false;
  std::vector<DelayTracePoint> out;
  while (std::getline(in, line)) {
    ++line_no;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    const std::string where = path + ":" + std::to_string(line_no);
    if (comma == std::string::npos) throw std::invalid_argument(where + ": expected two columns");
    const std::string a = Trim(line.substr(0, comma));
    const std::string b = Trim(line.substr(comma + 1));
    if (!have_header) {
      if (a == "stamp_ns" && b == "delay_ns") {
        seconds = false;
      } else if (a == "t_s" && b == "delay_s") {
        seconds = true;
      } else {
        throw std::invalid_argument(where + ": header must be 'stamp_ns,delay_ns' or 't_s,delay_s', got '" +
                                    line + "'");
      }
      have_header = true;
      continue;
    }
    DelayTracePoint p{ParseNs(a, seconds, where), ParseNs(b, seconds, where)};
    if (p.delay_ns < 0) throw std::invalid_argument(where + ": delay must be >= 0, got " + b);
    if (!out.empty() && p.stamp_ns <= out.back().stamp_ns) {
      throw std::invalid_argument(where + ": stamps must increase, got " + a);
    }
    out.push_back(p);
  }
  if (!have_header) throw std::invalid_argument(path + ": empty delay trace");
  if (out.empty()) throw std::invalid_argument(path + ": delay trace has no rows");
  return out;
}

LinkDecision DecideLink(const LinkModelParams& model, std::uint64_t run_seed,
                        std::uint64_t link_hash, std::int64_t stamp_ns, std::uint64_t seq) {
  for (const auto& w : model.outages) {
    if (stamp_ns >= w.start_ns && stamp_ns < w.end_ns) return {false, 0};
  }
  if (model.loss_probability > 0.0 &&
      DrawUniform01(run_seed, link_hash, seq, DrawStream::kLoss) < model.loss_probability) {
    return {false, 0};
  }
  switch (model.delay_kind) {
    case DelayKind::kConstant:
      return {true, model.delay_ns};
    case DelayKind::kUniform: {
      const double u = DrawUniform01(run_seed, link_hash, seq, DrawStream::kDelay);
      const auto span = static_cast<double>(model.max_delay_ns - model.min_delay_ns);
      return {true, model.min_delay_ns + static_cast<std::int64_t>(std::floor(u * span))};
    }
    case DelayKind::kTrace: {
      auto it = std::upper_bound(model.trace.begin(), model.trace.end(), stamp_ns,
                                 [](std::int64_t s, const DelayTracePoint& p) { return s < p.stamp_ns; });
      if (it == model.trace.begin()) return {true, model.trace.front().delay_ns};
      return {true, std::prev(it)->delay_ns};
    }
  }
  return {true, 0};
}

std::int64_t ApplyKeepOrder(const LinkModelParams& model, LinkOrderState& state,
                            std::int64_t visible_ns) {
  if (model.keep_order) visible_ns = std::max(visible_ns, state.last_visible_ns);
  state.last_visible_ns = std::max(state.last_visible_ns, visible_ns);
  return visible_ns;
}

void LinkTable::Set(const std::string& link, const LinkModelParams& model, SimTime from) {
  const auto colon = link.find(':');
  const std::string cls = link.substr(0, colon);
  const bool known = std::any_of(std::begin(kLinkClasses), std::end(kLinkClasses),
                                 [&](const char* c) { return cls == c; });
  if (!known) throw std::invalid_argument("LinkTable: unknown link class '" + cls + "' in link '" + link + "'");
  if (colon != std::string::npos) {
    const std::string key = link.substr(colon + 1);
    if (key.empty() || key.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("LinkTable: link key must be a non-negative integer, got '" + key +
                                  "' in link '" + link + "'");
    }
  }
  try {
    model.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (link '" + link + "')");
  }
  auto& sched = schedules_[link];
  auto it = std::find_if(sched.begin(), sched.end(), [&](const auto& e) { return e.first >= from.ns(); });
  if (it != sched.end() && it->first == from.ns()) {
    it->second = model;
  } else {
    sched.insert(it, {from.ns(), model});
  }
}

LinkTable::LinkHandle LinkTable::Find(const std::string& link_class, std::uint32_t key) const {
  LinkHandle h;
  if (auto it = schedules_.find(LinkName(link_class, key)); it != schedules_.end()) h.single = &it->second;
  if (auto it = schedules_.find(link_class); it != schedules_.end()) h.cls = &it->second;
  return h;
}

const LinkModelParams& LinkTable::Resolve(const LinkHandle& link, std::int64_t stamp_ns) const {
  auto pick = [stamp_ns](const Schedule* p) -> const LinkModelParams* {
    if (p == nullptr) return nullptr;
    const LinkModelParams* m = nullptr;
    for (const auto& [from, model] : *p) {
      if (from <= stamp_ns) m = &model;
    }
    return m;
  };
  if (const auto* m = pick(link.single)) return *m;
  if (const auto* m = pick(link.cls)) return *m;
  return default_model_;
}

const LinkModelParams& LinkTable::Resolve(const std::string& link_class, std::uint32_t key,
                                          std::int64_t stamp_ns) const {
  return Resolve(Find(link_class, key), stamp_ns);
}

std::optional<LinkModelParams> LinkTable::FixedModel(const std::string& link_class, std::uint32_t key) const {
  const LinkHandle h = Find(link_class, key);
  // The single link overrides its class from its first entry on; before it the class applies.
  const Schedule* s = h.single != nullptr ? h.single : h.cls;
  if (s == nullptr) return default_model_;
  if (s->size() != 1 || s->front().first > 0) return std::nullopt;
  return s->front().second;
}

std::string LinkTable::LinkName(const std::string& link_class, std::uint32_t key) {
  return link_class + ":" + std::to_string(key);
}

}  // namespace hpp
