// Non-rigid ICP with a per-vertex affine transform (Amberg, Romdhani and Vetter, "Optimal Step
// Nonrigid ICP Algorithms for Surface Registration", CVPR 2007): for each stiffness alpha of a
// decreasing schedule, alternate correspondences and the exact minimiser of
//   ||(alpha M (x) G) X||^2 + ||W (D X - U)||^2,
// M the edge-vertex incidence matrix, G = diag(1, 1, 1, gamma), D the template's vertices in
// homogeneous form, U their targets, W the weights. Pairs on a hole's rim, with incompatible
// normals or too far apart get weight 0; scan points pull the template surface too (a symmetric
// term the paper leaves out, which keeps thin parts from being skipped). Coordinates are scaled by
// the template's size, so alpha does not depend on units, and above 2000 vertices the stiffness is
// scaled by the vertex count over 2000, so that a finer template is not more pliable.
#pragma once

#include <vector>

#include "tstn/geometry/fitting/scan.h"
#include "tstn/geometry/fitting/surface_search.h"

namespace tstn::geometry {

struct NonrigidIcpOptions {
  std::vector<double> stiffness = {10.0, 5.0, 2.5, 1.5, 1.0};  // alpha schedule, decreasing, for 2000 vertices
  int iterations_per_stiffness = 3;  // at most; a stage ends early once vertices move < 0.1 mm
  double gamma = 1.0;                // weight of the translation column against the linear part
  double max_distance = 0.03;        // metres: farther pairs are dropped
  double max_normal_angle = 60.0;    // degrees
  double scan_weight = 0.5;          // the scan-to-template term's total weight against the other's
  int scan_samples = 6000;           // scan points pulling the template
  // Weight of each vertex's pull back to where it started (its transform to the identity), against
  // a data pair's 1: the surface distance does not see a vertex slide along the surface, and
  // without it vertices the body fit had placed well slid away.
  double stay = 0.01;
};

struct NonrigidIcpResult {
  Vertices vertices;    // #V the deformed template
  int iterations = 0;   // solves
  double last_pairs = 0.0;  // fraction of template vertices paired in the last solve
};

// source  the template placed near the scan (the body-model fit). Its faces give the edges.
NonrigidIcpResult nonrigid_icp(const Mesh& source, const Scan& scan, const SurfaceSearch& search,
                               const NonrigidIcpOptions& options = {});

}  // namespace tstn::geometry
