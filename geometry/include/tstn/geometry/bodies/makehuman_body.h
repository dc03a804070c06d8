// The MakeHuman body model, loaded from a MakeHuman 1.x / MPFB2 asset folder (CC0), such as
// ../shared/data/makehuman (its README describes the files). The skin is the `body` group of
// base.obj (vertices 0 to 13379, quads triangulated); identities come from the macro targets
// interpolated as MakeHuman does; the rig is cmu_mb (31 bones with CMU names), with joints at the
// centroids of the shaped joint cubes, and the given skin weights. Units are converted from
// decimetres to metres; Y is up and the body faces +Z.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tstn/geometry/bodies/body_model.h"

namespace tstn::geometry {

// MakeHuman's macro sliders, each in [0, 1]; the defaults are its neutral setting.
struct MakeHumanMacro {
  double gender = 0.5;       // 0 female, 1 male
  double age = 0.5;          // 0 baby (1 year), 0.1875 child (10), 0.5 young (25), 1 old (90)
  double muscle = 0.5;       // 0 min, 0.5 average, 1 max
  double weight = 0.5;       // 0 min, 0.5 average, 1 max
  double height = 0.5;       // 0.5 neutral; 1 full max-height target, 0 full min-height target
  double proportions = 0.5;  // 0.5 neutral; 1 ideal, 0 uncommon
  double african = 1.0 / 3, asian = 1.0 / 3, caucasian = 1.0 / 3;  // normalised to sum to 1
};

// The weight of each macro target file (relative to targets/macrodetails) for these sliders, by
// the rule of the asset folder's README: a product of one hat-interpolation coefficient per
// category named in the file. Zero weights are left out. Throws tstn::InvalidInput for a slider
// outside [0, 1] or races that do not sum to a positive value.
std::vector<std::pair<std::string, double>> makehuman_target_weights(const MakeHumanMacro& macro);

class MakeHumanBody final : public BodyModel {
 public:
  // beta entries are offsets from the neutral sliders, in this order (so 0 is the neutral body):
  enum Parameter { kGender = 0, kAge, kMuscle, kWeight, kHeight, kProportions, kAfrican, kAsian,
                   kCaucasian, kNumParameters };

  // Reads base.obj, the cmu_mb rig and weights. Targets are read when an identity first needs them.
  // Throws tstn::IoError or tstn::ModelError naming the file that is missing or malformed.
  explicit MakeHumanBody(const std::filesystem::path& folder);
  ~MakeHumanBody() override;

  // neutral + beta, clamped to [0, 1], races renormalised.
  static MakeHumanMacro macro_from_beta(const Eigen::VectorXd& beta);

  std::string name() const override { return "makehuman"; }
  const Skeleton& skeleton() const override;
  const Faces& faces() const override;
  Eigen::Index num_vertices() const override;
  const SkinWeights& skin_weights() const override;
  const std::vector<int>& part_labels() const override;
  std::vector<std::string> shape_parameter_names() const override;
  // Where the shape stops changing: the sliders' [0, 1] (macro_from_beta clamps them), and a race's
  // weight from 0 up, without end (the weights are shares of their sum, so a larger one keeps
  // moving the shape toward that race).
  std::vector<ShapeRange> shape_parameter_ranges() const override;
  Vertices rest_vertices(const Eigen::VectorXd& beta) const override;
  JointPositions joints(const Eigen::VectorXd& beta) const override;

  // All 19,158 base-mesh vertices (body and helpers) for the sliders, in metres.
  Vertices shaped_base(const MakeHumanMacro& macro) const;
  // The unshaped base mesh (metres), and the number of its vertices that form the body.
  const Vertices& base_vertices() const;
  static constexpr Eigen::Index kBodyVertices = 13380;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
};

}  // namespace tstn::geometry
