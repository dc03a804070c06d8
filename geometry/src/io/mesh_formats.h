// The per-format readers and writers behind mesh_io.h. Readers get the whole file as bytes and the
// path only for messages; they return a mesh that still has to pass validate_mesh.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "tstn/geometry/io/mesh_io.h"

namespace tstn::geometry::internal {

MeshFile parse_obj(std::string_view text, const std::string& file, const MeshReadOptions& options);
MeshFile parse_ply(std::string_view bytes, const std::string& file);
MeshFile parse_off(std::string_view text, const std::string& file);
MeshFile parse_stl(std::string_view bytes, const std::string& file);

std::string format_obj(const Mesh& mesh);
std::string format_ply(const Mesh& mesh, const MeshWriteOptions& options);
std::string format_off(const Mesh& mesh);
std::string format_stl(const Mesh& mesh);  // binary
// The bytes of `mesh` in `format`, as write_mesh writes them.
std::string format_mesh(const Mesh& mesh, MeshFormat format, const MeshWriteOptions& options);

// Appends the fan triangulation of a polygon with corners c[0..n).
template <typename Corners, typename Out>
void triangulate_fan(const Corners& c, std::size_t n, Out&& emit) {
  for (std::size_t k = 1; k + 1 < n; ++k) emit(c[0], c[k], c[k + 1]);
}

}  // namespace tstn::geometry::internal
