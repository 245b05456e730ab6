#pragma once
// Test helper: the message of the ConfigError that `f` throws, "" if it throws none.
#include <functional>
#include <string>

#include "core/config/config_node.h"

namespace hpp {

inline std::string ConfigErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace hpp
