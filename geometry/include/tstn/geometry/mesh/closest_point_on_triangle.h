// The closest point of a triangle to a query point (Ericson, Real-Time Collision Detection, 5.1.5),
// with its barycentric coordinates: the exact point-to-surface primitive behind penetration depths
// and the dense-sampling oracle of the surface Hausdorff distance.
#pragma once

#include <Eigen/Core>

namespace tstn::geometry {

struct TrianglePoint {
  Eigen::Vector3d point;        // on the triangle (edges and corners included)
  Eigen::Vector3d barycentric;  // weights of a, b, c; non-negative, sum 1
};

// Degenerate triangles are handled: the result is the closest point of their segment or corner.
TrianglePoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace tstn::geometry
