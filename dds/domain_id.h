#pragma once
// DDS domain id of a run: from the command line if given, else env HPP_DOMAIN_ID, else 0.
// Valid range 0..232 (Fast DDS computes UDP ports from it; >= 233 makes create_participant exit).

#include <optional>

namespace hpp {

inline constexpr int kMaxDomainId = 232;

// Throws std::invalid_argument ("HPP_DOMAIN_ID must be an integer in 0..232, got 'x'" or
// "domain_id must be in 0..232, got 300").
int ResolveDomainId(std::optional<int> from_command_line);

}  // namespace hpp
