// A linear basis of a body model's rest shapes: the directions in which its identities' rest meshes
// differ from the mean shape, from shapes drawn across the model's range (an SVD of their offsets, each
// with its translation removed). It lets a network estimate a posed mesh's own rest shape from the frame alone
// (tstn/network/model/modules.h, carry_source), without the shape parameters that made it: a
// body model's shape parameters need not act linearly (MakeHuman's do not), the basis is linear.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "tstn/geometry/bodies/body_model.h"

namespace tstn::geometry {

struct ShapeBasisOptions {
  int samples = 96;             // shapes drawn (beside the mean shape)
  int held_out = 8;             // further shapes the error is measured on
  int max_components = 24;      // shape directions kept at most
  double energy = 0.99999;      // fewer are kept where they already hold this share of the offsets' energy
  double beta_range = 0.0;      // shape parameters drawn from [-range, range]; 0: 0.5 for makehuman, 1.8 else
  std::uint64_t seed = 1;
};

struct ShapeBasis {
  // 3 #V by K, orthonormal columns, entry 3 v + c for coordinate c of vertex v, each free of
  // translation (its x, y and z entries sum to 0).
  Eigen::MatrixXd basis;
  double rms_error = 0;         // metres, per vertex, of held-out shapes projected onto the basis
  double max_error = 0;         // metres, the largest vertex error of those
};

// Throws tstn::InvalidInput when `samples` or `max_components` is below 1.
ShapeBasis fit_shape_basis(const BodyModel& body, const ShapeBasisOptions& options = {});

}  // namespace tstn::geometry
