#pragma once
// The base scenario of the scenario fault tests: name, a 100 s run, `extra` (sections of the
// test's own), and a plant of 4 WT (ids 1001..1004) and 2 ES (3001, 3002), no SPP.
#include <string>

namespace hpp {

inline std::string FourWtTwoEsScenario(const std::string& extra) {
  return "name: t\n"
         "duration_s: 100\n" +
         extra +
         "plants:\n"
         "  wpp: {count: 4}\n"
         "  ess: {count: 2}\n";
}

}  // namespace hpp
