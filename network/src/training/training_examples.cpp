#include "tstn/network/training/training_examples.h"

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"

namespace tstn::network {

MemoryExamples::MemoryExamples(geometry::Faces faces, std::vector<torch::Tensor> sequences, int window,
                               std::vector<Item> train, std::vector<Item> validation)
    : faces_(std::move(faces)), sequences_(std::move(sequences)), window_(window), train_(std::move(train)),
      validation_(std::move(validation)) {
  if (sequences_.empty()) throw InvalidInput("no sequences");
  for (const auto* list : {&train_, &validation_}) {
    for (const auto& it : *list) {
      if (it.source >= sequences_.size() || it.target >= sequences_.size() ||
          it.first_frame + static_cast<std::size_t>(window_) > static_cast<std::size_t>(sequences_[it.source].size(0))) {
        throw InvalidInput("an example refers to a missing identity or frames");
      }
    }
  }
}

std::size_t MemoryExamples::size(geometry::Split split) const { return split == geometry::Split::kTrain ? train_.size() : validation_.size(); }

Eigen::Index MemoryExamples::num_vertices() const { return sequences_.front().size(1); }

Example MemoryExamples::get(geometry::Split split, std::size_t index) const {
  const Item& it = (split == geometry::Split::kTrain ? train_ : validation_).at(index);
  const auto f = static_cast<int64_t>(it.first_frame);
  Example e;
  e.pose = centre_frames(sequences_[it.source].slice(0, f, f + window_)).to(torch::kFloat32);
  e.target = centre_frames(sequences_[it.target].slice(0, f, f + window_)).to(torch::kFloat32);
  e.identity = centre_frames(sequences_[it.target][0]).to(torch::kFloat32);
  e.source_rest = centre_frames(sequences_[it.source][0]).to(torch::kFloat32);
  return e;
}

}  // namespace tstn::network
