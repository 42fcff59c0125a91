// Deterministic seeding (see rng.h).
#include "core/rng.h"

namespace g2dp {

std::uint64_t Mix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t HashString(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64-bit offset basis
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;  // FNV prime
  }
  return Mix64(h);
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::string_view scenario_id, std::uint64_t step) {
  return Mix64(seed ^ Mix64(HashString(scenario_id) + step));
}

}  // namespace g2dp
