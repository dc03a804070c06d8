#include "tstn/geometry/io/mesh_io.h"

#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "mesh_formats.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/mesh/validate_mesh.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry {

using internal::lower_extension;

bool is_mesh_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl";
}

MeshFormat mesh_format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".stl") return MeshFormat::kStl;
  const bool sequence = ext == ".npz" || ext == ".glb";
  throw InvalidInput("unsupported mesh format '" + (ext.empty() ? std::string("(none)") : ext) + "'",
                     {path.string()}, std::string("use a .obj, .ply, .off or .stl file") +
                                          (sequence ? "; " + ext + " holds a sequence, even of one frame" : ""));
}

MeshFile read_mesh_file(const std::filesystem::path& path, const MeshReadOptions& options) {
  const MeshFormat format = mesh_format_from_path(path);
  const std::string file = path.string();
  if (!options.group.empty() && format != MeshFormat::kObj) {
    throw InvalidInput("group selection needs an OBJ file", {file},
                       "PLY, OFF and STL files have no groups; drop the group option");
  }
  return parse_mesh(internal::read_file(path), format, file, options);
}

MeshFile parse_mesh(std::string_view bytes, MeshFormat format, const std::string& file, const MeshReadOptions& options) {
  if (!options.group.empty() && format != MeshFormat::kObj) {
    throw InvalidInput("group selection needs an OBJ file", {file},
                       "PLY, OFF and STL files have no groups; drop the group option");
  }
  MeshFile result;
  switch (format) {
    case MeshFormat::kObj: result = internal::parse_obj(bytes, file, options); break;
    case MeshFormat::kPly: result = internal::parse_ply(bytes, file); break;
    case MeshFormat::kOff: result = internal::parse_off(bytes, file); break;
    case MeshFormat::kStl: result = internal::parse_stl(bytes, file); break;
  }
  if (options.allow_point_cloud && result.mesh.F.rows() == 0) {
    validate_points(result.mesh.V, {file});
  } else {
    result.degenerate_faces = validate_mesh(result.mesh, {file}).degenerate_faces;
  }
  return result;
}

Mesh read_mesh(const std::filesystem::path& path, const MeshReadOptions& options) {
  return read_mesh_file(path, options).mesh;
}

namespace internal {
std::string format_mesh(const Mesh& mesh, MeshFormat format, const MeshWriteOptions& options) {
  switch (format) {
    case MeshFormat::kObj: return format_obj(mesh);
    case MeshFormat::kPly: return format_ply(mesh, options);
    case MeshFormat::kOff: return format_off(mesh);
    case MeshFormat::kStl: return format_stl(mesh);
  }
  return {};
}
}  // namespace internal

void write_mesh(const std::filesystem::path& path, const Mesh& mesh,
                const MeshWriteOptions& options) {
  const MeshFormat format = mesh_format_from_path(path);
  validate_mesh(mesh, {path.string()}, /*warn_degenerate=*/false);
  const bool attributes = options.vertex_colours.rows() > 0 || !options.vertex_scalars.empty();
  if (attributes && format != MeshFormat::kPly) {
    throw InvalidInput("per-vertex colours and values are written to PLY only", {path.string()}, "write a .ply file");
  }
  if (options.vertex_colours.rows() > 0 && options.vertex_colours.rows() != mesh.V.rows()) {
    throw InvalidInput("the mesh has " + std::to_string(mesh.V.rows()) + " vertices and " +
                       std::to_string(options.vertex_colours.rows()) + " vertex colours", {path.string()});
  }
  for (const VertexScalar& s : options.vertex_scalars) {
    if (s.values.size() != mesh.V.rows()) {
      throw InvalidInput("the mesh has " + std::to_string(mesh.V.rows()) + " vertices and " +
                         std::to_string(s.values.size()) + " values of '" + s.name + "'", {path.string()});
    }
  }
  const std::string bytes = internal::format_mesh(mesh, format, options);
  write_file_atomically(path, [&bytes](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace tstn::geometry
