#include "tstn/network/dataset/dataset_examples.h"

#include <torch/torch.h>

#include <algorithm>
#include <set>

#include "tstn/geometry/core/error.h"

namespace tstn::network {
namespace {

torch::Tensor view(const float* data, int64_t frames, int64_t vertices) {
  // from_blob does not own the mapping: clone so that the example outlives nothing it needs.
  return torch::from_blob(const_cast<float*>(data), {frames, vertices, 3}, torch::kFloat32).clone();
}

// The subject of a motion named SUBJECT_TRIAL or SUBJECT-TRIAL (its source file's stem first), or -1.
int subject_of(const geometry::MotionSpec& motion) {
  for (const std::string& name : {std::filesystem::path(motion.source).stem().string(), motion.name}) {
    const std::size_t bar = name.find_first_of("_-");
    const std::string head = name.substr(0, bar);
    if (bar != std::string::npos && !head.empty() && head.size() <= 6 &&
        head.find_first_not_of("0123456789") == std::string::npos) {
      return std::stoi(head);
    }
  }
  return -1;
}

// Moves the training windows of the selection subjects' motions out of `train` into the result.
std::vector<geometry::WindowIndex> carve_selection(const geometry::DatasetReader& reader, const std::vector<int>& subjects,
                                                   std::vector<geometry::WindowIndex>& train, const std::string& folder) {
  const std::set<int> wanted(subjects.begin(), subjects.end());
  std::set<int> held;
  const std::vector<int> motions = reader.motions(geometry::Split::kTrain);
  for (int m : motions) {
    if (wanted.count(subject_of(reader.spec().motions.at(static_cast<std::size_t>(m))))) held.insert(m);
  }
  if (held.empty() || held.size() == motions.size()) {
    throw InvalidInput(std::string(held.empty() ? "no" : "every") + " training motion belongs to the selection subjects",
                       {folder}, "name training subjects that some, but not all, training motions (SUBJECT_TRIAL) come from");
  }
  std::vector<geometry::WindowIndex> selection;
  std::vector<geometry::WindowIndex> kept;
  for (const auto& w : train) (held.count(w.motion) ? selection : kept).push_back(w);
  train.swap(kept);
  return selection;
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
  if (!options.selection_subjects.empty()) {
    validation_ = carve_selection(*reader_, options.selection_subjects, train_, folder.string());
  } else {
    validation_ = reader_->windows(geometry::Split::kValidation, w);
  }
  if (validation_.empty() && options.selection_subjects.empty()) {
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
  e.source_rest = centre_frames(view(reader_->rest(w.source), 1, N)[0]);
  return e;
}

}  // namespace tstn::network
