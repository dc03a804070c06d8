#include "tstn/geometry/mesh/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {
namespace {

double box_squared_distance(const double* lo, const double* hi, const double* q) {
  double d = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = q[k] < lo[k] ? lo[k] - q[k] : (q[k] > hi[k] ? q[k] - hi[k] : 0.0);
    d += e * e;
  }
  return d;
}

}  // namespace

KdTree::KdTree(const Vertices& points, int leaf_size) {
  if (!points.allFinite()) throw InvalidInput("the kd-tree's points contain NaN or infinite coordinates");
  const Eigen::Index n = points.rows();
  order_.resize(static_cast<std::size_t>(n));
  std::iota(order_.begin(), order_.end(), Eigen::Index{0});
  points_.assign(points.data(), points.data() + 3 * n);
  if (n == 0) return;
  nodes_.reserve(static_cast<std::size_t>(2 * n / std::max(1, leaf_size) + 2));
  // Sort an index array, then pack the coordinates in tree order for cache-friendly leaves.
  build(0, static_cast<int>(n), std::max(1, leaf_size));
  std::vector<double> packed(points_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) {
    for (int k = 0; k < 3; ++k) packed[3 * i + k] = points(order_[i], k);
  }
  points_.swap(packed);
}

int KdTree::build(int begin, int end, int leaf_size) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Node node{};
  node.begin = begin;
  node.end = end;
  node.left = node.right = -1;
  for (int k = 0; k < 3; ++k) {
    node.lo[k] = std::numeric_limits<double>::infinity();
    node.hi[k] = -std::numeric_limits<double>::infinity();
  }
  for (int i = begin; i < end; ++i) {
    const double* p = &points_[3 * static_cast<std::size_t>(order_[i])];
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = std::min(node.lo[k], p[k]);
      node.hi[k] = std::max(node.hi[k], p[k]);
    }
  }
  if (end - begin > leaf_size) {
    int axis = 0;
    for (int k = 1; k < 3; ++k) {
      if (node.hi[k] - node.lo[k] > node.hi[axis] - node.lo[axis]) axis = k;
    }
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](Eigen::Index a, Eigen::Index b) {
                       return points_[3 * static_cast<std::size_t>(a) + axis] < points_[3 * static_cast<std::size_t>(b) + axis];
                     });
    node.left = build(begin, mid, leaf_size);
    node.right = build(mid, end, leaf_size);
  }
  nodes_[static_cast<std::size_t>(id)] = node;
  return id;
}

KdTree::Near KdTree::nearer_child(const Node& node, const double* q) const {
  const Node& a = nodes_[static_cast<std::size_t>(node.left)];
  const Node& b = nodes_[static_cast<std::size_t>(node.right)];
  Near c{node.left, node.right, box_squared_distance(a.lo, a.hi, q), box_squared_distance(b.lo, b.hi, q)};
  if (c.second_distance < c.first_distance) {
    std::swap(c.first, c.second);
    std::swap(c.first_distance, c.second_distance);
  }
  return c;
}

KdTree::Neighbour KdTree::nearest(const Eigen::Vector3d& q, double stop_below_squared) const {
  Neighbour best;
  if (nodes_.empty()) return best;
  const double p[3] = {q.x(), q.y(), q.z()};
  nearest(0, p, stop_below_squared, best);
  return best;
}

void KdTree::nearest(int id, const double* q, double stop, Neighbour& best) const {
  const Node& node = nodes_[static_cast<std::size_t>(id)];
  if (node.left < 0) {
    for (int i = node.begin; i < node.end; ++i) {
      const double* p = &points_[3 * static_cast<std::size_t>(i)];
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      const double d = dx * dx + dy * dy + dz * dz;
      if (d < best.squared_distance) {
        best.squared_distance = d;
        best.index = order_[static_cast<std::size_t>(i)];
      }
    }
    return;
  }
  const Near c = nearer_child(node, q);
  if (c.first_distance < best.squared_distance) nearest(c.first, q, stop, best);
  if (best.squared_distance < stop) return;
  if (c.second_distance < best.squared_distance) nearest(c.second, q, stop, best);
}

void KdTree::within(const Eigen::Vector3d& q, double radius, std::vector<Eigen::Index>& out) const {
  if (nodes_.empty() || !(radius >= 0.0)) return;
  const double p[3] = {q.x(), q.y(), q.z()};
  within(0, p, radius * radius, out);
}

void KdTree::within(int id, const double* q, double r2, std::vector<Eigen::Index>& out) const {
  const Node& node = nodes_[static_cast<std::size_t>(id)];
  if (box_squared_distance(node.lo, node.hi, q) > r2) return;
  if (node.left < 0) {
    for (int i = node.begin; i < node.end; ++i) {
      const double* p = &points_[3 * static_cast<std::size_t>(i)];
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      if (dx * dx + dy * dy + dz * dz <= r2) out.push_back(order_[static_cast<std::size_t>(i)]);
    }
    return;
  }
  within(node.left, q, r2, out);
  within(node.right, q, r2, out);
}

namespace {
bool nearer(const KdTree::Neighbour& a, const KdTree::Neighbour& b) { return a.squared_distance < b.squared_distance; }
}  // namespace

void KdTree::k_nearest(const Eigen::Vector3d& q, int k, std::vector<Neighbour>& out) const {
  out.clear();
  if (nodes_.empty() || k <= 0) return;
  const double p[3] = {q.x(), q.y(), q.z()};
  // A max-heap of the best k so far: its front is the one to beat.
  k_nearest(0, p, static_cast<std::size_t>(k), out);
  std::sort_heap(out.begin(), out.end(), nearer);
}

void KdTree::k_nearest(int id, const double* q, std::size_t k, std::vector<Neighbour>& heap) const {
  const Node& node = nodes_[static_cast<std::size_t>(id)];
  if (node.left < 0) {
    for (int i = node.begin; i < node.end; ++i) {
      const double* p = &points_[3 * static_cast<std::size_t>(i)];
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      const Neighbour candidate{order_[static_cast<std::size_t>(i)], dx * dx + dy * dy + dz * dz};
      if (heap.size() < k) {
        heap.push_back(candidate);
        std::push_heap(heap.begin(), heap.end(), nearer);
      } else if (candidate.squared_distance < heap.front().squared_distance) {
        std::pop_heap(heap.begin(), heap.end(), nearer);
        heap.back() = candidate;
        std::push_heap(heap.begin(), heap.end(), nearer);
      }
    }
    return;
  }
  const Near c = nearer_child(node, q);
  const auto worst = [&] { return heap.size() < k ? std::numeric_limits<double>::infinity() : heap.front().squared_distance; };
  if (c.first_distance < worst()) k_nearest(c.first, q, k, heap);
  if (c.second_distance < worst()) k_nearest(c.second, q, k, heap);
}

}  // namespace tstn::geometry
