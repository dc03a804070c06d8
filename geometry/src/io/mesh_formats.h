// The per-format readers and writers behind mesh_io.h. Readers get the whole file as bytes and the
// path only for messages; they return a mesh that still has to pass validate_mesh.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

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

inline bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

// Appends an arithmetic value's bytes in little-endian order, whatever the host's: the byte order
// of binary PLY (little), STL, .npy, zip and glTF.
template <typename T>
void append_little_endian(std::string& out, T value) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (!host_is_little_endian()) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  }
  out.append(reinterpret_cast<const char*>(raw), sizeof(T));
}

// Appends the fan triangulation of a polygon with corners c[0..n).
template <typename Corners, typename Out>
void triangulate_fan(const Corners& c, std::size_t n, Out&& emit) {
  for (std::size_t k = 1; k + 1 < n; ++k) emit(c[0], c[k], c[k + 1]);
}

}  // namespace tstn::geometry::internal
