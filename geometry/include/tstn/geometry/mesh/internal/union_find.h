// Disjoint sets with path halving and union by rank, for component and fan counting. Elements are
// 32-bit (5 bytes each with the rank), so that the sets of a mesh's 3 x #F corners stay small.
#pragma once

#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

namespace tstn::geometry::internal {

class UnionFind {
 public:
  // Throws std::length_error above 2^32 - 1 elements (callers check their sizes first).
  explicit UnionFind(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("UnionFind: more than 2^32 - 1 elements");
    parent_.resize(n);
    rank_.assign(n, 0);
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::size_t find(std::size_t x) {
    auto y = static_cast<std::uint32_t>(x);
    while (parent_[y] != y) {
      parent_[y] = parent_[parent_[y]];
      y = parent_[y];
    }
    return y;
  }
  void unite(std::size_t a, std::size_t b) {
    auto x = static_cast<std::uint32_t>(find(a)), y = static_cast<std::uint32_t>(find(b));
    if (x == y) return;
    if (rank_[x] < rank_[y]) std::swap(x, y);
    parent_[y] = x;
    if (rank_[x] == rank_[y]) ++rank_[x];
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> rank_;  // at most log2(n) < 33
};

}  // namespace tstn::geometry::internal
