#include "tstn/eval/sequence_metrics.h"

#include "tstn/error.h"
#include "tstn/eval/hausdorff.h"
#include "tstn/eval/rmsd.h"

namespace tstn::eval {

geometry::MeshSequence align_centroids(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction) {
  if (truth.num_frames() != prediction.num_frames()) {
    throw InvalidInput("the truth has " + std::to_string(truth.num_frames()) + " frames, the prediction " +
                       std::to_string(prediction.num_frames()));
  }
  geometry::MeshSequence out = prediction;
  for (std::size_t t = 0; t < out.frames.size(); ++t) {
    if (out.frames[t].rows() == 0 || truth.frames[t].rows() == 0) continue;
    out.frames[t].rowwise() += truth.frames[t].colwise().mean() - out.frames[t].colwise().mean();
  }
  return out;
}

SequenceMetrics sequence_metrics(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction_in,
                                 const geometry::Mesh& identity_rest, const geometry::BodyParts* parts,
                                 const SequenceMetricsOptions& options) {
  const geometry::MeshSequence prediction = options.align_centroids ? align_centroids(truth, prediction_in) : prediction_in;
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
