// The geometry regression check behind `tstn compare` and EXPECT_MESH_NEAR: how far apart two
// meshes or sequences are, as worst-frame vertex Hausdorff distance, RMSD and relative edge-length
// error, against optional tolerances.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

struct Comparison {
  Eigen::Index frames = 0;
  Eigen::Index vertices_a = 0, vertices_b = 0;
  bool corresponding = false;         // same vertex count: RMSD and edge error are defined
  double hausdorff = 0.0;             // worst frame, metres
  Eigen::Index hausdorff_frame = 0;
  double rmsd = 0.0;                  // worst frame, metres (NaN without correspondence)
  double rmsd_mean = 0.0;             // mean over frames, metres
  Eigen::Index rmsd_frame = 0;
  double edge_error = 0.0;            // worst frame of mean |len_B / len_A - 1| over A's edges
  Eigen::Index edge_frame = 0;
};

struct Tolerances {
  double max_hausdorff = std::numeric_limits<double>::infinity();   // metres
  double max_rmsd = std::numeric_limits<double>::infinity();        // metres
  double max_edge_error = std::numeric_limits<double>::infinity();  // relative
};

// A and B of the same frame count. Throws tstn::InvalidInput otherwise, or for empty input.
Comparison compare(const geometry::MeshSequence& A, const geometry::MeshSequence& B);
Comparison compare(const geometry::Mesh& A, const geometry::Mesh& B);

// The tolerances exceeded, each as "RMSD 0.012 m > 0.01 m (frame 3)"; empty when within. Throws
// tstn::InvalidInput when a tolerance needs correspondence that the comparison lacks.
std::vector<std::string> exceeded(const Comparison& c, const Tolerances& t);

// One line: "12 frames, 6890 vertices: Hausdorff 1.2 mm (frame 3), RMSD 0.4 mm, edge error 0.1 %".
std::string summary(const Comparison& c);

}  // namespace tstn::eval
