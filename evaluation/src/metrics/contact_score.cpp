#include "tstn/evaluation/metrics/contact_score.h"

#include <algorithm>
#include <string>
#include <vector>

#include "tstn/geometry/core/error.h"

namespace tstn::eval {
namespace {

std::vector<char> in_contact(const geometry::Vertices& V, const geometry::BodyParts& parts, double epsilon) {
  std::vector<char> mark(static_cast<std::size_t>(V.rows()), 0);
  for (const auto& c : geometry::find_contacts(V, parts, epsilon)) {
    mark[static_cast<std::size_t>(c.a)] = 1;
    mark[static_cast<std::size_t>(c.b)] = 1;
  }
  return mark;
}

}  // namespace

ContactScore contact_score(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction,
                           const geometry::BodyParts& parts, const ContactOptions& options) {
  if (truth.num_frames() != prediction.num_frames() || truth.num_frames() == 0) {
    throw InvalidInput("contact scores need two sequences of the same non-zero length, got " +
                       std::to_string(truth.num_frames()) + " and " + std::to_string(prediction.num_frames()));
  }
  ContactScore r;
  std::int64_t penetrating = 0;
  double depth = 0.0;
  for (std::size_t t = 0; t < truth.frames.size(); ++t) {
    at_frame(static_cast<long>(t), [&] {
      const auto a = in_contact(truth.frames[t], parts, options.epsilon);
      const auto b = in_contact(prediction.frames[t], parts, options.epsilon);
      if (a.size() != b.size()) {
        throw InvalidInput("the truth has " + std::to_string(a.size()) + " vertices, the prediction " +
                           std::to_string(b.size()));
      }
      for (std::size_t i = 0; i < a.size(); ++i) {
        r.truth_contacts += a[i];
        r.predicted_contacts += b[i];
        r.true_positives += a[i] & b[i];
      }
      for (const auto& p : geometry::find_penetrations(prediction.frames[t], parts, options.max_depth)) {
        ++penetrating;
        depth += p.depth;
        r.max_depth = std::max(r.max_depth, p.depth);
      }
    });
  }
  const auto ratio = [](std::int64_t num, std::int64_t den) {
    return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : 1.0;
  };
  r.precision = ratio(r.true_positives, r.predicted_contacts);
  r.recall = ratio(r.true_positives, r.truth_contacts);
  r.f1 = r.precision + r.recall > 0 ? 2 * r.precision * r.recall / (r.precision + r.recall) : 0.0;
  r.penetrating_per_frame = static_cast<double>(penetrating) / static_cast<double>(truth.num_frames());
  r.mean_depth = penetrating > 0 ? depth / static_cast<double>(penetrating) : 0.0;
  return r;
}

}  // namespace tstn::eval
