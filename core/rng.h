// Deterministic random draws: every generator is seeded from (seed, scenario id, step) by a
// SplitMix64 hash, so results do not depend on thread count, shard or scheduling.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace g2dp {

// One SplitMix64 step: z = x + 0x9e3779b97f4a7c15, then the SplitMix64 finaliser (a bijection).
std::uint64_t Mix64(std::uint64_t x);
// FNV-1a of a string, mixed.
std::uint64_t HashString(std::string_view text);
// Seed for (seed, scenario id, step): Mix64(seed ^ Mix64(HashString(id) + step)).
std::uint64_t DeriveSeed(std::uint64_t seed, std::string_view scenario_id, std::uint64_t step = 0);

using Rng = std::mt19937_64;

}  // namespace g2dp
