// Examples drawn from a dataset folder (tstn/geometry/dataset_reader.h): every window of T
// consecutive frames of every ordered pair of different identities of a split, each motion of
// that split. Frames come straight from the memory-mapped files.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "tstn/geometry/dataset/dataset_reader.h"
#include "tstn/network/training/training_examples.h"

namespace tstn::network {

struct DatasetExampleOptions {
  int window = 4;
  int stride = 1;               // between window starts
  bool rest_identity = false;   // show identities at rest instead of in another frame's pose
  std::uint64_t seed = 1;
  // A model-selection split carved from the training data, so that Val is never used to choose:
  // training motions named SUBJECT_TRIAL (or SUBJECT-TRIAL) of these subjects become the
  // "validation" windows of this source and leave training. Empty: the dataset's own Val split.
  std::vector<int> selection_subjects;
};

class DatasetExamples final : public ExampleSource {
 public:
  // Verifies every file's checksum first. Throws what DatasetReader and its verify() throw, and
  // tstn::InvalidInput when a split has no windows (a validation split of one identity pairs it
  // with itself instead), or when the selection subjects match no training motion or all of them.
  DatasetExamples(const std::filesystem::path& folder, const DatasetExampleOptions& options = {});
  std::size_t size(geometry::Split split) const override;
  Example get(geometry::Split split, std::size_t index) const override;
  const geometry::Faces& faces() const override { return reader_->faces(); }
  Eigen::Index num_vertices() const override { return reader_->num_vertices(); }
  int window() const override { return options_.window; }
  const geometry::DatasetReader& reader() const { return *reader_; }

 private:
  DatasetExampleOptions options_;
  std::unique_ptr<geometry::DatasetReader> reader_;
  std::vector<geometry::WindowIndex> train_, validation_;
};

}  // namespace tstn::network
