#include "tstn/geometry/mesh/edges.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace tstn::geometry {

Edges edges(const Faces& F) {
  std::vector<std::pair<int, int>> all;
  all.reserve(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k);
      const int b = F(f, (k + 1) % 3);
      if (a == b) continue;  // a degenerate face has no edge there
      all.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  Edges E(static_cast<Eigen::Index>(all.size()), 2);
  for (std::size_t e = 0; e < all.size(); ++e) {
    E(static_cast<Eigen::Index>(e), 0) = all[e].first;
    E(static_cast<Eigen::Index>(e), 1) = all[e].second;
  }
  return E;
}

}  // namespace tstn::geometry
