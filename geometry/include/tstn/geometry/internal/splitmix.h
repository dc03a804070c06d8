// SplitMix64 (Steele et al. 2014): a stateless mix of 64 bits. Dataset windows and training steps
// derive their randomness from hashes of their indices with it, so that any subset of them is
// reproducible on its own.
#pragma once

#include <cstdint>

namespace tstn::geometry::internal {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace tstn::geometry::internal
