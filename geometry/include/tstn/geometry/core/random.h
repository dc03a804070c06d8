// Seeded randomness without state: SplitMix64 (Steele, Lea and Flood 2014) mixes 64 bits, and every
// random choice in tstn (dataset windows, training steps, evaluation triples, Hausdorff's point
// order) is a hash of its indices, so that any subset of them is reproducible on its own.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace tstn::geometry {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Fisher-Yates with the swap partner of position i-1 drawn as splitmix64(seed * 0x9e37 + i) % i:
// the same order for the same seed and size, on every machine.
template <typename T>
void seeded_shuffle(std::vector<T>& v, std::uint64_t seed) {
  for (std::size_t i = v.size(); i > 1; --i) {
    std::swap(v[i - 1], v[splitmix64(seed * 0x9e37 + i) % i]);
  }
}

}  // namespace tstn::geometry
