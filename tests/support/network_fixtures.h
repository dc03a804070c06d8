// Small in-memory training data and network options for the network's tests: ellipsoid identities
// under one shared twisting, bending motion, and a network small enough to train in seconds.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <torch/torch.h>

#include "tstn/geometry/mesh/primitives.h"
#include "tstn/network/model/modules.h"
#include "tstn/network/model/skinning_rig.h"
#include "tstn/network/model/tensor_convert.h"
#include "tstn/network/training/trainer.h"
#include "tstn/network/training/training_examples.h"

namespace tstn::test {

// Ellipsoid identities under one shared twisting, bending motion, in memory.
inline std::shared_ptr<network::MemoryExamples> synthetic(int T = 4, int frames = 12) {
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);  // 42 vertices
  const double radii[4][3] = {{1.0, 1.6, 0.8}, {1.4, 1.2, 1.0}, {0.8, 1.9, 0.7}, {1.2, 1.4, 0.9}};
  std::vector<torch::Tensor> seqs;
  for (const auto& r : radii) {
    std::vector<torch::Tensor> f;
    for (int t = 0; t < frames; ++t) {
      geometry::Vertices V = base.V;
      for (Eigen::Index v = 0; v < V.rows(); ++v) {
        const double y = V(v, 1);
        const double a = 0.6 * std::sin(0.5 * t) * y;  // twist grows with height
        const double x = V(v, 0), z = V(v, 2);
        V(v, 0) = r[0] * (std::cos(a) * x - std::sin(a) * z) + 0.3 * std::sin(0.4 * t) * y * y;
        V(v, 2) = r[2] * (std::sin(a) * x + std::cos(a) * z);
        V(v, 1) = r[1] * y;
      }
      f.push_back(network::to_tensor(V));
    }
    seqs.push_back(torch::stack(f));
  }
  std::vector<network::MemoryExamples::Item> train, val;
  for (std::size_t s = 0; s < 3; ++s) {
    for (std::size_t g = 0; g < 3; ++g) {
      for (std::size_t f = 0; f + static_cast<std::size_t>(T) <= static_cast<std::size_t>(frames); ++f) {
        if (s != g) train.push_back({s, g, f});
      }
    }
  }
  for (std::size_t f = 0; f + static_cast<std::size_t>(T) <= static_cast<std::size_t>(frames); ++f) val.push_back({0, 3, f});
  return std::make_shared<network::MemoryExamples>(base.F, seqs, T, train, val);
}

inline network::NetworkOptions tiny(int T = 4) {
  network::NetworkOptions o;
  o.window = T;
  o.width = 16;
  o.global_hidden = 16;
  o.lstm_hidden = 8;
  o.lstm_layers = 1;
  return o;
}

inline network::TrainOptions quick(int epochs, int steps) {
  network::TrainOptions t;
  t.epochs = epochs;
  t.steps_per_epoch = steps;
  t.validation_examples = 4;
  return t;
}

// A small rig: three parts along y, each a jittered ring of vertices.
inline network::SkinningRig ring_rig(int per_part) {
  network::SkinningRig rig;
  rig.parents = {-1, 0, 1};
  const int N = 3 * per_part;
  rig.template_rest.resize(N, 3);
  rig.weights = Eigen::MatrixXd::Zero(N, 3);
  rig.joint_regressor = Eigen::MatrixXd::Zero(3, N);
  for (int p = 0; p < 3; ++p) {
    for (int k = 0; k < per_part; ++k) {
      const double a = 2 * M_PI * k / per_part;
      const int v = p * per_part + k;
      rig.template_rest.row(v) << (0.1 + 0.03 * (k % 3)) * std::cos(a), 0.4 * p + 0.1 * std::sin(3 * a), 0.08 * std::sin(a);
      rig.weights(v, p) = 1.0;
      rig.joint_regressor(p, v) = 1.0 / per_part;
    }
  }
  return rig;
}

// Options of a small skinned generator on N vertices and J joints.
inline network::NetworkOptions skinned_options(int N, int J, network::Temporal temporal, int window) {
  network::NetworkOptions o;
  o.num_vertices = N;
  o.num_joints = J;
  o.window = window;
  o.width = 16;
  o.temporal = temporal;
  o.lstm_hidden = 16;
  o.lstm_layers = 1;
  o.pointwise_hidden = 8;
  o.global_hidden = 16;
  o.decoder = network::DecoderKind::kMlp;
  o.output = network::OutputKind::kSkinned;
  o.pooled_discriminator = true;
  return o;
}

// A carry_source generator on the ring rig, its shape basis the first four coordinates, untrained.
inline network::Generator carry_source_generator(int window) {
  torch::manual_seed(6);
  network::NetworkOptions o = skinned_options(72, 3, window > 1 ? network::Temporal::kPointwise : network::Temporal::kNone, window);
  o.carry_source = true;
  o.shape_components = 4;
  network::Generator g(o);
  network::SkinningRig rig = ring_rig(24);
  rig.shape_basis = Eigen::MatrixXd::Identity(216, 4);
  g->set_rig(rig);
  g->eval();
  return g;
}

}  // namespace tstn::test
