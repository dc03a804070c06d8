#include "tstn/evaluation/report/heat_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/mesh_io.h"

namespace tstn::eval {

Eigen::RowVector3d heat_colour(double t) {
  t = std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4.0 * t - 3.0), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4.0 * t - 2.0), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4.0 * t - 1.0), 0.0, 1.0);
  return {r, g, b};
}

Colours heat_colours(const Eigen::VectorXd& values, const HeatScale& scale) {
  const double top = scale.max > 0 ? scale.max : (values.size() > 0 ? values.maxCoeff() : 0.0);
  Colours c(values.size(), 3);
  for (Eigen::Index v = 0; v < values.size(); ++v) c.row(v) = heat_colour(top > 0 ? values(v) / top : 0.0);
  return c;
}

void write_heat_map_ply(const std::filesystem::path& path, const geometry::Mesh& mesh,
                        const Eigen::VectorXd& values, const HeatScale& scale) {
  if (values.size() != mesh.num_vertices()) {
    throw InvalidInput("the heat map has " + std::to_string(values.size()) + " values for " +
                           std::to_string(mesh.num_vertices()) + " vertices",
                       {path.string()});
  }
  geometry::MeshWriteOptions options;
  options.vertex_colours = heat_colours(values, scale);
  options.vertex_scalars = {{"quality", values}};
  options.comment = "tstn per-vertex error heat map, metres";
  geometry::write_mesh(path, mesh, options);
}

}  // namespace tstn::eval
