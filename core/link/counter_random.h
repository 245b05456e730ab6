#pragma once
// Counter-based (stateless) random draws for the link models (SPEC R-T4).
//
// A draw is a pure function of (run seed, link hash, message seq, stream index):
//   u = SplitMix64(seed ^ SplitMix64(link ^ SplitMix64(seq ^ SplitMix64(stream)))) >> 11 * 2^-53
// so u is uniform in [0, 1) and does not depend on the order in which messages arrive or on how
// many other links exist: a lockstep run and an in-process run see the same draws. SplitMix64 is
// the finaliser of Steele, Lea and Flood (2014); it passes BigCrush as a counter hash.

#include <cstdint>
#include <string_view>

namespace hpp {

// One round of the SplitMix64 finaliser (bijective 64-bit mix).
constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// 64-bit FNV-1a hash of a link name such as "plant->asset:7" (portable, fixed).
constexpr std::uint64_t HashLinkName(std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : name) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

// Streams of independent draws per message.
enum class DrawStream : std::uint32_t { kLoss = 1, kDelay = 2 };

// Uniform draw in [0, 1) with 53 random bits.
constexpr double DrawUniform01(std::uint64_t seed, std::uint64_t link_hash, std::uint64_t seq,
                               DrawStream stream) {
  const std::uint64_t h = SplitMix64(
      seed ^ SplitMix64(link_hash ^ SplitMix64(seq ^ SplitMix64(static_cast<std::uint64_t>(stream)))));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace hpp
