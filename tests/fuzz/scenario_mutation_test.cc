// Deterministic mutations of the shipped scenarios (issue #7): each mutant must either parse or
// be rejected with hpp::ConfigError whose message names the file and line ("fuzz.yaml:<line>",
// SPEC §9). Any other exception fails the test with the mutation that caused it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "core/config/config_node.h"
#include "core/scenario/scenario.h"

namespace hpp {
namespace {

struct Seed {
  std::string name;
  std::string text;
};

std::vector<Seed> Seeds() {
  std::vector<Seed> out;
  for (const char* dir : {HPP_LAUNCH_DIR, HPP_LAUNCH_DIR "/studies"}) {
    if (!std::filesystem::is_directory(dir)) continue;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& p : files) {
      std::ifstream in(p);
      std::stringstream ss;
      ss << in.rdbuf();
      out.push_back({p.filename().string(), ss.str()});
    }
  }
  return out;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// "fuzz.yaml:" followed by a digit.
bool NamesFileAndLine(const std::string& what) {
  const std::string tag = "fuzz.yaml:";
  for (auto pos = what.find(tag); pos != std::string::npos; pos = what.find(tag, pos + 1)) {
    const std::size_t d = pos + tag.size();
    if (d < what.size() && std::isdigit(static_cast<unsigned char>(what[d]))) return true;
  }
  return false;
}

// Parses one mutant; returns an empty string when the outcome is acceptable, else a description.
std::string Outcome(const std::string& text) {
  try {
    (void)ParseScenario(text, "fuzz.yaml");
    return "";
  } catch (const ConfigError& e) {
    if (NamesFileAndLine(e.what())) return "";
    return std::string("ConfigError without fuzz.yaml:<line>: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("unexpected ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "unexpected non-std exception";
  }
}

// Runs every mutant made by `mutate` for every seed; reports each bad outcome (at most a few per
// seed so that a systematic problem does not flood the log). Returns the number of mutants.
int Check(const std::function<void(const std::string&, const std::function<void(const std::string&, std::string)>&)>& mutate) {
  int count = 0;
  for (const auto& seed : Seeds()) {
    int failures = 0;
    mutate(seed.text, [&](const std::string& what, std::string mutant) {
      ++count;
      const std::string bad = Outcome(mutant);
      if (!bad.empty() && ++failures <= 3) {
        ADD_FAILURE() << seed.name << " " << what << ": " << bad << "\n--- mutant ---\n" << mutant;
      }
    });
    EXPECT_EQ(failures, 0) << seed.name;
  }
  return count;
}

TEST(ScenarioMutationTest, SeedsAreShippedAndParse) {
  const auto seeds = Seeds();
  int scenarios = 0;
  for (const auto& s : seeds) {
    if (s.text.find("study:") != std::string::npos) continue;
    ++scenarios;
    EXPECT_EQ(Outcome(s.text), "") << s.name;
    EXPECT_NO_THROW((void)ParseScenario(s.text, "fuzz.yaml")) << s.name;
  }
  EXPECT_GE(scenarios, 4);
}

TEST(ScenarioMutationTest, Truncations) {
  const int n = Check([](const std::string& text, const auto& emit) {
    for (int k = 0; k < 24; ++k) {
      const std::size_t cut = text.size() * static_cast<std::size_t>(k) / 24;
      emit("truncated at byte " + std::to_string(cut), text.substr(0, cut));
    }
  });
  EXPECT_GT(n, 100);
}

TEST(ScenarioMutationTest, ByteFlips) {
  const int n = Check([](const std::string& text, const auto& emit) {
    const std::string values{':', '[', '{', '\t', '"', '\0', '\xff', '-'};
    for (int k = 0; k < 40; ++k) {
      const std::size_t pos = (text.size() * static_cast<std::size_t>(k) + 7) / 40;
      if (pos >= text.size()) continue;
      for (char c : values) {
        std::string m = text;
        m[pos] = c;
        emit("byte " + std::to_string(pos) + " := " + std::to_string(static_cast<unsigned char>(c)), m);
      }
    }
  });
  EXPECT_GT(n, 1000);
}

TEST(ScenarioMutationTest, DeletedLines) {
  const int n = Check([](const std::string& text, const auto& emit) {
    const auto lines = Lines(text);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      auto m = lines;
      m.erase(m.begin() + static_cast<std::ptrdiff_t>(i));
      emit("line " + std::to_string(i + 1) + " deleted", Join(m));
    }
  });
  EXPECT_GT(n, 100);
}

// Every number in the text (not inside a word) replaced by each bad value.
TEST(ScenarioMutationTest, NumbersReplaced) {
  const int n = Check([](const std::string& text, const auto& emit) {
    const std::vector<std::string> bad{".nan", ".NaN", ".inf", "-.inf", "1e308", "1e400", "-1", "-1e308",
                                       "text", "0", "9223372036854775808", "0x10"};
    int numbers = 0;
    for (std::size_t i = 0; i < text.size() && numbers < 40; ++i) {
      const bool starts = std::isdigit(static_cast<unsigned char>(text[i])) &&
                          (i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_' ||
                                       text[i - 1] == '.' || text[i - 1] == '-'));
      if (!starts) continue;
      std::size_t j = i;
      while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.' || text[j] == 'e' ||
                                 text[j] == 'E'))
        ++j;
      if (j < text.size() && std::isalpha(static_cast<unsigned char>(text[j]))) {
        i = j;
        continue;  // part of a word ("3d")
      }
      ++numbers;
      for (const auto& b : bad) {
        emit("number '" + text.substr(i, j - i) + "' at byte " + std::to_string(i) + " := " + b,
             text.substr(0, i) + b + text.substr(j));
      }
      i = j;
    }
  });
  EXPECT_GT(n, 500);
}

// A "key: value" line repeated right after itself.
TEST(ScenarioMutationTest, DuplicatedKeys) {
  const int n = Check([](const std::string& text, const auto& emit) {
    const auto lines = Lines(text);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto& l = lines[i];
      const auto colon = l.find(':');
      if (colon == std::string::npos || l.find_first_not_of(" -") == colon || l[l.find_first_not_of(' ')] == '#') continue;
      auto m = lines;
      std::string dup = l;
      // "  - {a: 1}" items are list entries, not keys: repeat the map inside instead.
      const auto dash = dup.find("- ");
      if (dash != std::string::npos && dash == dup.find_first_not_of(' ')) dup.replace(dash, 2, "  ");
      m.insert(m.begin() + static_cast<std::ptrdiff_t>(i) + 1, dup);
      emit("line " + std::to_string(i + 1) + " duplicated", Join(m));
    }
  });
  EXPECT_GT(n, 50);
}

// The value of each "key: value" line replaced by a value of another type.
TEST(ScenarioMutationTest, WrongTypes) {
  const int n = Check([](const std::string& text, const auto& emit) {
    const auto lines = Lines(text);
    const std::vector<std::string> values{"[1, 2]", "{a: 1}", "", "~", "true", "\"12\"", "[[]]", "&a 1", "*a"};
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto colon = lines[i].find(": ");
      if (colon == std::string::npos || lines[i].find('#') < colon) continue;
      for (const auto& v : values) {
        auto m = lines;
        m[i] = lines[i].substr(0, colon + 2) + v;
        emit("line " + std::to_string(i + 1) + " value := " + v, Join(m));
      }
    }
  });
  EXPECT_GT(n, 500);
}

// Complex (non-scalar) keys at several levels, found by the fuzzer (defect 3 of KnownLoaderDefectsAreFixed).
TEST(ScenarioMutationTest, NonScalarKeys) {
  const int n = Check([](const std::string& text, const auto& emit) {
    const auto lines = Lines(text);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto colon = lines[i].find(": ");
      const auto first = lines[i].find_first_not_of(' ');
      if (colon == std::string::npos || first == std::string::npos || lines[i][first] == '#' || lines[i][first] == '-') continue;
      auto m = lines;
      m[i] = lines[i].substr(0, first) + "? [" + lines[i].substr(first, colon - first) + "]\n" +
             lines[i].substr(0, first) + lines[i].substr(colon);
      emit("line " + std::to_string(i + 1) + " key made a list", Join(m));
    }
  });
  EXPECT_GT(n, 20);
}

TEST(ScenarioMutationTest, CheckerRejectsWrongExceptionsAndUnlocatedMessages) {
  // The acceptance rule itself: a located ConfigError is fine, a bare one is not.
  EXPECT_TRUE(NamesFileAndLine("fuzz.yaml:12:5: grid.inertia_s: expected a number > 0"));
  EXPECT_FALSE(NamesFileAndLine("fuzz.yaml: cannot open file"));
  EXPECT_FALSE(NamesFileAndLine("grid.inertia_s: bad"));
  EXPECT_EQ(Outcome("name: [unclosed"), "");  // syntax error, located
}

// Minimal reproducers of the three loader defects the mutations found (all fixed, issue #7). Each
// must be rejected with a located ConfigError that names its own cause; the base document is
// valid on its own, so a rejection can only come from the defect's input.
TEST(ScenarioMutationTest, KnownLoaderDefectsAreFixed) {
  const std::string base = "name: x\nhpp: {p_ref_mw: 1}\nplants:\n  ess: {count: 1}\n";
  ASSERT_NO_THROW((void)ParseScenario(base, "fuzz.yaml"));
  struct Case {
    std::string text;
    std::string expected;  // in the message
  };
  const std::vector<Case> cases = {
      {base + "duration_s: 1e308\n", "fuzz.yaml:5:13: duration_s"},       // (1) too large for SimTime
      {"# only a comment\n", "fuzz.yaml:1"},                               // (2) empty document
      {"", "fuzz.yaml:1"},                                                 // (2)
      {"? [a]\n: 1\n", "a key must be a plain name"},                      // (3) non-scalar key
      {base + "? {b: 1}\n: 2\n", "a key must be a plain name"},            // (3) beside valid settings
  };
  for (const Case& c : cases) {
    try {
      (void)ParseScenario(c.text, "fuzz.yaml");
      ADD_FAILURE() << "parsed, but must be rejected:\n" << c.text;
    } catch (const ConfigError& e) {
      EXPECT_TRUE(NamesFileAndLine(e.what())) << e.what();
      EXPECT_THAT(e.what(), ::testing::HasSubstr(c.expected)) << c.text;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ConfigError: " << e.what() << "\n" << c.text;
    }
  }
}

}  // namespace
}  // namespace hpp
