// The correspondences of every fitting stage, both ways: template vertices to their closest scan
// points, and scan points to the closest point of the current template's surface (a face and its
// barycentric weights). Pairs on a hole's rim, with incompatible normals, or too far apart are
// dropped (Amberg, Romdhani and Vetter 2007, 3.2).
#pragma once

#include <vector>

#include "tstn/geometry/fitting/scan.h"
#include "tstn/geometry/fitting/surface_search.h"

namespace tstn::geometry::internal {

struct PairRules {
  double max_distance = 1e9;     // metres
  double max_normal_angle = 70;  // degrees; a zero normal on either side passes
  bool oriented = true;          // false: normals of unknown sign, compared by |cos|
};

struct TemplateToScan {
  Eigen::Index vertex = -1;   // template vertex
  Eigen::Vector3d target;     // its closest scan point
  Eigen::Vector3d normal;     // the scan's normal there (may be zero)
  double distance = 0.0;
};

struct ScanToTemplate {
  Eigen::Index point = -1;           // scan point
  Eigen::Vector3i corners;           // the template face's vertices
  Eigen::Vector3d barycentric;       // weights of the closest template point on them
  Eigen::Vector3d normal;            // the template's normal there
  double distance = 0.0;
};

// which  indices into V (template vertices to pair). V, N  #V by 3 positions and unit normals.
std::vector<TemplateToScan> pair_template_to_scan(const Vertices& V, const Vertices& N, const std::vector<Eigen::Index>& which,
                                                  const SurfaceSearch& scan, const PairRules& rules);

// which  indices into scan.points. current  the template now; its search is built here.
std::vector<ScanToTemplate> pair_scan_to_template(const Scan& scan, const std::vector<Eigen::Index>& which, const Mesh& current,
                                                  const PairRules& rules);

// n indices spread evenly over [0, size) (all of them when size <= n).
std::vector<Eigen::Index> spread_indices(Eigen::Index size, Eigen::Index n);

// About n of the points, spread evenly in space rather than in index order: the lowest index in
// each cell of a grid whose cell size is searched for so that about n cells are occupied. A body's
// vertices are not even (MakeHuman's face and hands hold many), and a sample by index would fit
// the face and neglect the legs. All of them when there are at most n.
std::vector<Eigen::Index> even_samples(const Vertices& points, Eigen::Index n);

}  // namespace tstn::geometry::internal
