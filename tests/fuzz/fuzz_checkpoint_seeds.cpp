// Writes the seed corpus of fuzz_checkpoint into DIR/checkpoint: small valid inference models, each
// of another architecture, so that mutations start from every kind of record the loader reads.
//   fuzz_checkpoint_seeds DIR
#include <filesystem>
#include <iostream>
#include <iterator>

#include "tstn/geometry/mesh/primitives.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/skinning_rig.h"

namespace fs = std::filesystem;
using namespace tstn;

namespace {

network::NetworkOptions small(int window, network::Temporal temporal, network::DecoderKind decoder) {
  network::NetworkOptions o;
  o.window = window;
  o.temporal = temporal;
  o.decoder = decoder;
  o.width = 8;
  o.global_hidden = 8;
  o.lstm_hidden = 4;
  o.lstm_layers = 1;
  return o;
}

// The structured generator of the shipped models: two joints, the lower half of the body on the root.
network::NetworkOptions skinned() {
  network::NetworkOptions o = small(1, network::Temporal::kNone, network::DecoderKind::kMlp);
  o.output = network::OutputKind::kSkinned;
  o.num_joints = 2;
  return o;
}

network::SkinningRig rig_of(const geometry::Mesh& body) {
  network::SkinningRig rig;
  rig.parents = {-1, 0};
  rig.template_rest = body.V;
  rig.weights = Eigen::MatrixXd::Zero(body.V.rows(), 2);
  for (Eigen::Index v = 0; v < body.V.rows(); ++v) rig.weights(v, body.V(v, 1) > 0 ? 1 : 0) = 1;
  rig.joint_regressor = rig.weights.transpose();
  for (int j = 0; j < 2; ++j) rig.joint_regressor.row(j) /= rig.weights.col(j).sum();
  return rig;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_checkpoint_seeds DIR\n";
    return 2;
  }
  const fs::path out = fs::path(argv[1]) / "checkpoint";
  fs::create_directories(out);
  const geometry::Mesh body = geometry::make_icosphere(0, 0.5);  // 12 vertices, 20 triangles
  const struct {
    const char* name;
    network::NetworkOptions options;
  } seeds[] = {
      {"frame.pt", small(1, network::Temporal::kNone, network::DecoderKind::kMlp)},
      {"window.pt", small(3, network::Temporal::kPointwise, network::DecoderKind::kMlp)},
      {"global.pt", small(2, network::Temporal::kGlobal, network::DecoderKind::kSpadain)},
      {"skinned.pt", skinned()},
  };
  for (const auto& s : seeds) {
    network::LoadedModel m;
    m.info.network = s.options;
    m.info.network.num_vertices = static_cast<int>(body.V.rows());
    m.generator = network::Generator(m.info.network);
    if (m.info.network.output == network::OutputKind::kSkinned) m.generator->set_rig(rig_of(body));
    m.faces = body.F;
    network::save_model(m, out / s.name);
    network::load_model(out / s.name);  // a seed the loader refuses would start the fuzzer nowhere
  }
  std::cout << "wrote " << std::size(seeds) << " checkpoint seeds to " << out.string() << "\n";
  return 0;
}
