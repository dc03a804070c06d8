#include "tstn/geometry/bodies/skeleton.h"

#include <set>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {

int Skeleton::find(const std::string& name) const {
  for (int j = 0; j < size(); ++j) {
    if (names[static_cast<std::size_t>(j)] == name) return j;
  }
  return -1;
}

std::vector<int> Skeleton::children(int j) const {
  std::vector<int> out;
  for (int k = 0; k < size(); ++k) {
    if (parents[static_cast<std::size_t>(k)] == j) out.push_back(k);
  }
  return out;
}

void Skeleton::validate(const std::string& what) const {
  if (names.empty()) throw InvalidInput(what + ": the skeleton has no joints");
  if (names.size() != parents.size()) {
    throw InvalidInput(what + ": " + std::to_string(names.size()) + " joint names but " +
                       std::to_string(parents.size()) + " parents");
  }
  std::set<std::string> seen;
  for (int j = 0; j < size(); ++j) {
    const std::string& n = names[static_cast<std::size_t>(j)];
    if (!seen.insert(n).second) throw InvalidInput(what + ": joint name '" + n + "' repeats");
    const int p = parents[static_cast<std::size_t>(j)];
    if ((j == 0) != (p < 0) || p >= j) {
      throw InvalidInput(what + ": joint '" + n + "' (" + std::to_string(j) + ") has parent " +
                             std::to_string(p),
                         {}, "joint 0 must be the only root and every parent must precede its child");
    }
  }
}

}  // namespace tstn::geometry
