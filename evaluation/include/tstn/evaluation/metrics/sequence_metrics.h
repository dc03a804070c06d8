// All of Table 1's metrics for one predicted sequence against its ground truth: the unit that
// `tstn evaluate` averages over pairs and `tstn compare` thresholds.
#pragma once

#include <optional>

#include "tstn/evaluation/metrics/contact_score.h"
#include "tstn/evaluation/metrics/edge_error.h"
#include "tstn/evaluation/metrics/velocity.h"
#include "tstn/geometry/bodies/contacts.h"
#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

struct SequenceMetrics {
  double hausdorff = 0.0;          // vertex HDF, mean over frames, metres
  double hausdorff_max = 0.0;      // worst frame, metres
  double rmsd = 0.0;               // mean over frames, metres
  double rmsd_max = 0.0;           // worst frame, metres
  VelocityError velocity;          // frames >= 2 only; zero otherwise
  EdgeError edges;                 // against the identity's rest edge lengths
  std::optional<ContactScore> contacts;  // when body parts are given
};

struct SequenceMetricsOptions {
  // Translate each predicted frame so that its centroid is the truth's before measuring
  // (geometry::align_centroids): the
  // methods are not told where the target's root is (a taller body stands higher), so shape and
  // local motion are compared root-aligned, as in root-relative pose errors.
  bool align_centroids = true;
  VelocityOptions velocity;
  ContactOptions contacts;
};

// truth, prediction  equal length and vertex count; identity_rest  the target at rest (its edge
// lengths are the reference of the edge error). Throws tstn::InvalidInput naming the frame.
SequenceMetrics sequence_metrics(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction,
                                 const geometry::Mesh& identity_rest, const geometry::BodyParts* parts = nullptr,
                                 const SequenceMetricsOptions& options = {});

}  // namespace tstn::eval
