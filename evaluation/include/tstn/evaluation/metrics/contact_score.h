// How well a prediction keeps the ground truth's body-part contacts, and how much it interpenetrates
// (docs/design.md, Evaluation, Contacts). A vertex is in contact in a frame when it belongs to a contact
// pair (geometry/contacts.h); precision and recall compare the in-contact vertex sets of the
// prediction and the truth, pooled over frames. With no contact on either side a score is 1.
#pragma once

#include <cstdint>

#include "tstn/geometry/bodies/contacts.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

struct ContactOptions {
  double epsilon = 0.01;    // metres: contact distance
  double max_depth = 0.03;  // metres: deepest penetration looked for
};

struct ContactScore {
  double precision = 1.0;
  double recall = 1.0;
  double f1 = 1.0;
  std::int64_t truth_contacts = 0;      // in-contact vertex-frames of the truth
  std::int64_t predicted_contacts = 0;  // of the prediction
  std::int64_t true_positives = 0;      // in both
  double penetrating_per_frame = 0.0;   // mean count of penetrating vertices in the prediction
  double mean_depth = 0.0;              // metres, over those vertices
  double max_depth = 0.0;               // metres
};

// truth, prediction  equal length and vertex count, the labels' connectivity. Throws
// tstn::InvalidInput otherwise, naming the frame.
ContactScore contact_score(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction,
                           const geometry::BodyParts& parts, const ContactOptions& options = {});

}  // namespace tstn::eval
