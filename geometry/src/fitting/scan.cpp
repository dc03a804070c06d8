#include "tstn/geometry/fitting/scan.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/parallel_for.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/point_cloud_io.h"
#include "tstn/geometry/mesh/kd_tree.h"
#include "tstn/geometry/mesh/normals.h"
#include "tstn/geometry/mesh/validate_mesh.h"

namespace tstn::geometry {

Vertices estimate_point_normals(const Vertices& points, int neighbours) {
  const KdTree tree(points);
  Vertices normals = Vertices::Zero(points.rows(), 3);
  const int k = std::max(3, neighbours);
  parallel_for(points.rows(), [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
    std::vector<KdTree::Neighbour> near;
    for (std::ptrdiff_t i = begin; i < end; ++i) {
      tree.k_nearest(points.row(i).transpose(), k, near);
      if (near.size() < 3) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& n : near) mean += points.row(n.index).transpose();
      mean /= static_cast<double>(near.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto& n : near) {
        const Eigen::Vector3d d = points.row(n.index).transpose() - mean;
        cov += d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      if (eig.info() == Eigen::Success && eig.eigenvalues()(1) > 0.0) normals.row(i) = eig.eigenvectors().col(0).transpose();
    }
  }, 256);
  return normals;
}

Scan make_scan(const Mesh& mesh, const std::string& name) {
  validate_mesh(mesh, {name}, /*warn_degenerate=*/false);
  Scan scan;
  scan.points = mesh.V;
  scan.faces = mesh.F;
  scan.normals = vertex_normals(mesh.V, mesh.F);
  scan.name = name;
  return scan;
}

Scan make_scan(const Vertices& points, const Vertices& normals, const std::string& name, int normal_neighbours) {
  validate_points(points, {name});
  Scan scan;
  scan.points = points;
  scan.name = name;
  const bool given = normals.rows() == points.rows();
  if (normals.rows() != 0 && !given) {
    throw InvalidInput("the cloud has " + std::to_string(points.rows()) + " points and " + std::to_string(normals.rows()) +
                           " normals", {name}, "give one normal per point, or none");
  }
  scan.normals = given ? normals : Vertices::Zero(points.rows(), 3);
  bool missing = false;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double n = scan.normals.row(i).norm();
    if (std::isfinite(n) && n > 1e-12) {
      scan.normals.row(i) /= n;
    } else {
      scan.normals.row(i).setZero();
      missing = true;
    }
  }
  if (missing) {
    const Vertices estimated = estimate_point_normals(points, normal_neighbours);
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      if (scan.normals.row(i).isZero()) scan.normals.row(i) = estimated.row(i);
    }
    scan.oriented = false;
  }
  return scan;
}

Scan read_scan(const std::filesystem::path& path, const ScanReadOptions& options) {
  const std::string file = path.string();
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    throw InvalidInput("the scan's scale must be a positive number", {file}, "for example 0.001 for a scan in millimetres");
  }
  Scan scan;
  if (is_point_cloud_path(path)) {
    const PointCloudFile cloud = read_pcd(path);
    scan = make_scan(cloud.points * options.scale, cloud.normals, file, options.normal_neighbours);
  } else {
    if (!is_mesh_path(path)) {
      const std::string ext = path.extension().string();
      throw InvalidInput("unsupported scan format '" + (ext.empty() ? std::string("(none)") : ext) + "'", {file},
                         "use a .obj, .ply, .off or .stl mesh, or a .ply or .pcd point cloud");
    }
    MeshReadOptions read;
    read.allow_point_cloud = true;
    const MeshFile mesh = read_mesh_file(path, read);
    if (mesh.mesh.F.rows() == 0) {
      scan = make_scan(mesh.mesh.V * options.scale, mesh.normals, file, options.normal_neighbours);
    } else {
      scan = make_scan(Mesh{mesh.mesh.V * options.scale, mesh.mesh.F}, file);
    }
  }
  return scan;
}

}  // namespace tstn::geometry
