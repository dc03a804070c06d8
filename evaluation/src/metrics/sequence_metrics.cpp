#include "tstn/evaluation/metrics/sequence_metrics.h"

#include "tstn/evaluation/metrics/hausdorff.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/centroid.h"

namespace tstn::eval {

SequenceMetrics sequence_metrics(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction_in,
                                 const geometry::Mesh& identity_rest, const geometry::BodyParts* parts,
                                 const SequenceMetricsOptions& options) {
  const geometry::MeshSequence prediction = options.align_centroids ? geometry::align_centroids(truth, prediction_in) : prediction_in;
  SequenceMetrics m;
  const FrameSeries h = vertex_hausdorff(truth, prediction);
  m.hausdorff = h.mean;
  m.hausdorff_max = h.max;
  const FrameSeries r = rmsd(truth, prediction);
  m.rmsd = r.mean;
  m.rmsd_max = r.max;
  if (truth.num_frames() >= 2) m.velocity = velocity_error(truth, prediction, options.velocity);
  m.edges = edge_error(identity_rest, prediction);
  if (parts) m.contacts = contact_score(truth, prediction, *parts, options.contacts);
  return m;
}

}  // namespace tstn::eval
