#include "dds/domain_id.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace hpp {

int ResolveDomainId(std::optional<int> from_command_line) {
  if (from_command_line) {
    if (*from_command_line < 0 || *from_command_line > kMaxDomainId) {
      throw std::invalid_argument("domain_id must be in 0.." + std::to_string(kMaxDomainId) + ", got " +
                                  std::to_string(*from_command_line));
    }
    return *from_command_line;
  }
  const char* env = std::getenv("HPP_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  const std::string text(env);
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 0 || value > kMaxDomainId) {
    throw std::invalid_argument("HPP_DOMAIN_ID must be an integer in 0.." + std::to_string(kMaxDomainId) +
                                ", got '" + text + "'");
  }
  return value;
}

}  // namespace hpp
