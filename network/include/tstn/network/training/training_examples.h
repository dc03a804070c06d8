// Where training and validation examples come from: T-frame windows of one identity's motion, the
// identity that is to take it, and the ground truth. Root translation is removed here: every frame
// is centred on its own vertex centroid (docs/design.md, Inference). An interface, so that the trainer
// builds with nothing but libtorch (TSTN_NETWORK_ONLY) and tests can feed it from memory.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <torch/types.h>

#include "tstn/geometry/core/split.h"
#include "tstn/geometry/mesh/mesh.h"
#include "tstn/network/model/tensor_convert.h"

namespace tstn::network {

struct Example {
  torch::Tensor pose;      // [T, N, 3] float32, centred per frame
  torch::Tensor identity;  // [N, 3] float32, centred
  torch::Tensor target;    // [T, N, 3] float32, centred per frame
  // [N, 3] float32, centred: the source identity at rest. A given_source_rest model trains on it
  // (NetworkOptions), and refuses an example without it.
  torch::Tensor source_rest;
};

class ExampleSource {
 public:
  virtual ~ExampleSource() = default;
  virtual std::size_t size(geometry::Split split) const = 0;
  virtual Example get(geometry::Split split, std::size_t index) const = 0;
  virtual const geometry::Faces& faces() const = 0;
  virtual Eigen::Index num_vertices() const = 0;
  virtual int window() const = 0;
};

// Examples held in memory: sequences of identities sharing faces; example k pairs source and target
// identities and a window start, all from explicit lists (for tests and small tools).
class MemoryExamples final : public ExampleSource {
 public:
  struct Item {
    std::size_t source, target, first_frame;
  };
  // sequences[i] is identity i's T_i x N x 3 motion (all the same motion); identity i is shown in
  // frame 0 of its own sequence.
  MemoryExamples(geometry::Faces faces, std::vector<torch::Tensor> sequences, int window,
                 std::vector<Item> train, std::vector<Item> validation);
  std::size_t size(geometry::Split split) const override;
  Example get(geometry::Split split, std::size_t index) const override;
  const geometry::Faces& faces() const override { return faces_; }
  Eigen::Index num_vertices() const override;
  int window() const override { return window_; }

 private:
  geometry::Faces faces_;
  std::vector<torch::Tensor> sequences_;
  int window_;
  std::vector<Item> train_, validation_;
};

}  // namespace tstn::network
