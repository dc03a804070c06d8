#include "tstn/geometry/fitting/internal/correspondences.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "tstn/geometry/core/parallel_for.h"
#include "tstn/geometry/mesh/normals.h"

namespace tstn::geometry::internal {
namespace {

bool compatible(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const PairRules& rules) {
  if (a.isZero() || b.isZero()) return true;
  const double c = a.dot(b);
  return (rules.oriented ? c : std::abs(c)) >= std::cos(rules.max_normal_angle * M_PI / 180.0);
}

// make(k, pair) for every k < count, in parallel; the pairs it accepted (returned true for), in order.
template <typename Pair, typename Make>
std::vector<Pair> accepted_pairs(std::size_t count, const Make& make) {
  std::vector<Pair> all(count);
  std::vector<char> keep(count, 0);
  parallel_for(static_cast<std::ptrdiff_t>(count), [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
    for (std::ptrdiff_t k = begin; k < end; ++k) keep[static_cast<std::size_t>(k)] = make(static_cast<std::size_t>(k), all[static_cast<std::size_t>(k)]);
  }, 512);
  std::vector<Pair> out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    if (keep[k]) out.push_back(all[k]);
  }
  return out;
}

}  // namespace

std::vector<Eigen::Index> spread_indices(Eigen::Index size, Eigen::Index n) {
  const Eigen::Index m = std::min(size, std::max<Eigen::Index>(n, 0));
  std::vector<Eigen::Index> out(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) out[static_cast<std::size_t>(i)] = i * size / m;
  return out;
}

std::vector<Eigen::Index> even_samples(const Vertices& points, Eigen::Index n) {
  if (points.rows() <= n) return spread_indices(points.rows(), points.rows());
  const Eigen::RowVector3d lo = points.colwise().minCoeff();
  const double extent = std::max((points.colwise().maxCoeff() - lo).maxCoeff(), 1e-12);
  auto sample = [&](double cell) {
    std::unordered_map<std::uint64_t, Eigen::Index> first;
    first.reserve(static_cast<std::size_t>(2 * n));
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      std::uint64_t key = 0;
      for (int k = 0; k < 3; ++k) key = key * 2097152u + static_cast<std::uint64_t>((points(i, k) - lo(k)) / cell);
      first.emplace(key, i);  // keeps the lowest index of the cell
    }
    std::vector<Eigen::Index> out;
    out.reserve(first.size());
    for (const auto& [key, i] : first) out.push_back(i);
    std::sort(out.begin(), out.end());
    return out;
  };
  // Occupied cells fall as the cell grows: bisect its logarithm for about n of them.
  double small = extent / 2e6, large = extent;
  std::vector<Eigen::Index> best = sample(large);
  for (int it = 0; it < 30; ++it) {
    const double mid = std::sqrt(small * large);
    std::vector<Eigen::Index> s = sample(mid);
    if (static_cast<Eigen::Index>(s.size()) > n) {
      small = mid;
    } else {
      large = mid;
      best = std::move(s);
    }
    if (large / small < 1.02) break;
  }
  return best;
}

std::vector<TemplateToScan> pair_template_to_scan(const Vertices& V, const Vertices& N, const std::vector<Eigen::Index>& which,
                                                  const SurfaceSearch& scan, const PairRules& rules) {
  return accepted_pairs<TemplateToScan>(which.size(), [&](std::size_t k, TemplateToScan& pair) {
    const Eigen::Index i = which[k];
    const SurfaceHit hit = scan.closest(V.row(i).transpose());
    const double d = std::sqrt(hit.squared_distance);
    if (hit.on_border || d > rules.max_distance || !compatible(N.row(i).transpose(), hit.normal, rules)) return false;
    pair = {i, hit.point, hit.normal, d};
    return true;
  });
}

std::vector<ScanToTemplate> pair_scan_to_template(const Scan& scan, const std::vector<Eigen::Index>& which, const Mesh& current,
                                                  const PairRules& rules) {
  const Scan surface = make_scan(current, "the template");
  const SurfaceSearch search(surface);
  return accepted_pairs<ScanToTemplate>(which.size(), [&](std::size_t k, ScanToTemplate& pair) {
    const Eigen::Index j = which[k];
    const SurfaceHit hit = search.closest(scan.points.row(j).transpose());
    const double d = std::sqrt(hit.squared_distance);
    if (d > rules.max_distance || !compatible(scan.normals.row(j).transpose(), hit.normal, rules)) return false;
    pair = {j, current.F.row(hit.face).transpose(), hit.barycentric, hit.normal, d};
    return true;
  });
}

}  // namespace tstn::geometry::internal
