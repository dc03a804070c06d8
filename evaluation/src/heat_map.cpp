#include "tstn/eval/heat_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>

#include "tstn/error.h"
#include "tstn/geometry/atomic_file.h"

namespace tstn::eval {
namespace {

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86 and ARM are little-endian, as the header says
  out.append(bytes, sizeof(T));
}

}  // namespace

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
  const Colours colours = heat_colours(values, scale);
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment tstn per-vertex error heat map, metres\n"
                    "element vertex " + std::to_string(mesh.num_vertices()) +
                    "\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
                    "element face " + std::to_string(mesh.num_faces()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(mesh.V(v, k)));
    for (int k = 0; k < 3; ++k) put(out, static_cast<std::uint8_t>(std::lround(255.0 * colours(v, k))));
    put(out, static_cast<float>(values(v)));
  }
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    put(out, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(mesh.F(f, k)));
  }
  geometry::write_file_atomically(path, [&](std::ostream& stream) { stream.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

}  // namespace tstn::eval
