#include "tstn/network/dataset/dataset_examples.h"

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"

namespace tstn::network {
namespace {

torch::Tensor view(const float* data, int64_t frames, int64_t vertices) {
  // from_blob does not own the mapping: clone so that the example outlives nothing it needs.
  return torch::from_blob(const_cast<float*>(data), {frames, vertices, 3}, torch::kFloat32).clone();
}

}  // namespace

DatasetExamples::DatasetExamples(const std::filesystem::path& folder, const DatasetExampleOptions& options)
    : options_(options), reader_(std::make_unique<geometry::DatasetReader>(folder)) {
  reader_->verify();  // a damaged frame would train silently on garbage
  geometry::WindowOptions w;
  w.length = options.window;
  w.stride = options.stride;
  w.rest_identity = options.rest_identity;
  w.seed = options.seed;
  train_ = reader_->windows(geometry::Split::kTrain, w);
  validation_ = reader_->windows(geometry::Split::kValidation, w);
  if (validation_.empty()) {
    w.include_same = true;
    validation_ = reader_->windows(geometry::Split::kValidation, w);
  }
  if (train_.empty()) {
    throw InvalidInput("the dataset has no training windows of " + std::to_string(options.window) + " frames",
                       {folder.string()}, "it needs two training identities and motions at least that long");
  }
}

std::size_t DatasetExamples::size(geometry::Split split) const { return split == geometry::Split::kTrain ? train_.size() : validation_.size(); }

Example DatasetExamples::get(geometry::Split split, std::size_t index) const {
  const geometry::WindowIndex& w = (split == geometry::Split::kTrain ? train_ : validation_).at(index);
  const int64_t N = reader_->num_vertices();
  const int T = options_.window;
  Example e;
  e.pose = centre_frames(view(reader_->frames(w.source, w.motion, w.first_frame, T), T, N));
  e.target = centre_frames(view(reader_->frames(w.target, w.motion, w.first_frame, T), T, N));
  const float* id = w.identity_motion < 0 ? reader_->rest(w.target)
                                          : reader_->frames(w.target, w.identity_motion, w.identity_frame, 1);
  e.identity = centre_frames(view(id, 1, N)[0]);
  return e;
}

}  // namespace tstn::network
