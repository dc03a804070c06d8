// PCL scans into geometry::Scan. Beside polygon_mesh.cpp, the other translation unit with PCL's
// headers.
#include "tstn/pcl/fit_template.h"

#include <cmath>

#include "tstn/geometry/core/error.h"
#include "tstn/pcl/polygon_mesh.h"

namespace tstn::pcl {
namespace {

// The finite points of a cloud of PointT, with their normals when PointT has them.
template <typename PointT, bool kNormals>
geometry::Scan cloud_scan(const ::pcl::PointCloud<PointT>& cloud, const std::string& what) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const PointT& p = cloud[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) kept.push_back(i);
  }
  if (kept.empty()) {
    throw InvalidInput(what + " has no point with finite coordinates (" + std::to_string(cloud.size()) + " points)", {},
                       "give a cloud of the scanned body");
  }
  geometry::Vertices P(static_cast<Eigen::Index>(kept.size()), 3), N;
  if constexpr (kNormals) N.resize(P.rows(), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const PointT& p = cloud[kept[k]];
    P.row(static_cast<Eigen::Index>(k)) << p.x, p.y, p.z;
    if constexpr (kNormals) {
      N.row(static_cast<Eigen::Index>(k)) << p.normal_x, p.normal_y, p.normal_z;
      if (!N.row(static_cast<Eigen::Index>(k)).allFinite()) N.row(static_cast<Eigen::Index>(k)).setZero();
    }
  }
  return geometry::make_scan(P, N, what);
}

}  // namespace

geometry::Scan to_scan(const ::pcl::PointCloud<::pcl::PointNormal>& cloud, const std::string& what) {
  return cloud_scan<::pcl::PointNormal, true>(cloud, what);
}

geometry::Scan to_scan(const ::pcl::PointCloud<::pcl::PointXYZ>& cloud, const std::string& what) {
  return cloud_scan<::pcl::PointXYZ, false>(cloud, what);
}

geometry::Scan to_scan(const ::pcl::PolygonMesh& mesh, const std::string& what) {
  const geometry::Mesh m = to_mesh(mesh, what);  // no polygons: a bare cloud, its positions only
  return m.F.rows() > 0 ? geometry::make_scan(m, what) : geometry::make_scan(m.V, geometry::Vertices(), what);
}

geometry::FitTemplateResult fit_template(const geometry::BodyModel& body, const ::pcl::PointCloud<::pcl::PointNormal>& scan,
                                         const geometry::FitTemplateOptions& options) {
  return geometry::fit_template(body, to_scan(scan), options);
}

geometry::FitTemplateResult fit_template(const geometry::BodyModel& body, const ::pcl::PolygonMesh& scan,
                                         const geometry::FitTemplateOptions& options) {
  return geometry::fit_template(body, to_scan(scan), options);
}

}  // namespace tstn::pcl
