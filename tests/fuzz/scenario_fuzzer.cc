// libFuzzer target for the scenario loader (issue #7): the input bytes are a scenario file.
//
// Expected outcomes: the text parses into a Scenario, or ParseScenario throws hpp::ConfigError
// whose message names the source and line ("fuzz.yaml:<line>"), as SPEC §9 asks of bad input.
// Everything else is a bug and aborts so that libFuzzer saves the input: any other exception
// type, a ConfigError without file and line, and of course crashes, hangs, leaks and sanitizer
// reports (the build uses -fsanitize=fuzzer,address,undefined; see bench/fuzz_scenario.sh).
// Nothing is tolerated: a loader defect found here is fixed, not listed.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "core/config/config_node.h"
#include "core/scenario/scenario.h"

namespace {

// "fuzz.yaml:" followed by a digit.
bool NamesFileAndLine(const std::string& what) {
  const std::string tag = "fuzz.yaml:";
  for (auto pos = what.find(tag); pos != std::string::npos; pos = what.find(tag, pos + 1)) {
    const std::size_t d = pos + tag.size();
    if (d < what.size() && what[d] >= '0' && what[d] <= '9') return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hpp::Scenario sc = hpp::ParseScenario(text, "fuzz.yaml");
    // Touch the derived data so that lazily computed parts run too.
    volatile std::size_t n = sc.Assets().size() + sc.GridEvents().size();
    (void)n;
  } catch (const hpp::ConfigError& e) {
    const std::string what = e.what();
    if (!NamesFileAndLine(what)) {
      std::fprintf(stderr, "BUG: ConfigError without fuzz.yaml:<line>: %s\n", what.c_str());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "BUG: unexpected exception %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "BUG: unexpected non-std exception\n");
    std::abort();
  }
  return 0;
}
