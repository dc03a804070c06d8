// Per-vertex error fields as heat maps, like the paper's Figures 3 and 4: a blue-green-yellow-red
// colour scale, either fixed (the same metres-to-colour mapping across meshes, for side-by-side
// comparison) or normalised to each field's maximum. Written as PLY with per-vertex colours and
// the raw value as `quality`, which MeshLab shows directly.
#pragma once

#include <filesystem>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::eval {

using Colours = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // #V by 3 in [0, 1]

struct HeatScale {
  double max = 0.0;  // the value drawn red, metres; 0 normalises to the field's own maximum
};

// t in [0, 1] (clamped): blue (0) through green and yellow to red (1).
Eigen::RowVector3d heat_colour(double t);

// One colour per value under the scale.
Colours heat_colours(const Eigen::VectorXd& values, const HeatScale& scale = {});

// Writes a binary little-endian PLY through write_mesh: x y z, uchar red green blue, and float
// quality (the value). Atomic. Throws tstn::InvalidInput when #values differs from #V, tstn::IoError when it cannot write.
void write_heat_map_ply(const std::filesystem::path& path, const geometry::Mesh& mesh,
                        const Eigen::VectorXd& values, const HeatScale& scale = {});

}  // namespace tstn::eval
