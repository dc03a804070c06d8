// Fitting the body's template to a PCL scan (geometry/fitting): a pcl::PointCloud of PointNormal or
// PointXYZ, or a pcl::PolygonMesh (a mesh, or a bare cloud when it has no polygons). Invalid (NaN)
// points are dropped, and zero or missing normals are estimated (their sign then unknown). The
// fitted template comes back as a PolygonMesh in the template's vertex order. Link tstn::pcl.
#pragma once

#include <string>

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "tstn/geometry/fitting/fit_template.h"

namespace tstn::pcl {

// Each throws tstn::InvalidInput, naming `what`, for a cloud without a finite point.
geometry::Scan to_scan(const ::pcl::PointCloud<::pcl::PointNormal>& cloud, const std::string& what = "the cloud");
geometry::Scan to_scan(const ::pcl::PointCloud<::pcl::PointXYZ>& cloud, const std::string& what = "the cloud");
geometry::Scan to_scan(const ::pcl::PolygonMesh& mesh, const std::string& what = "the PolygonMesh");

// One-shot forms: the scan converted, then geometry::fit_template.
geometry::FitTemplateResult fit_template(const geometry::BodyModel& body, const ::pcl::PointCloud<::pcl::PointNormal>& scan,
                                         const geometry::FitTemplateOptions& options = {});
geometry::FitTemplateResult fit_template(const geometry::BodyModel& body, const ::pcl::PolygonMesh& scan,
                                         const geometry::FitTemplateOptions& options = {});

}  // namespace tstn::pcl
