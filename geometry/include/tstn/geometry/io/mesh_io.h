// Reading and writing single meshes in OBJ, PLY (ASCII and binary), OFF and STL (read in either
// encoding, corners welded by position; written binary).
// Readers triangulate quads and polygons (as a fan from the first corner, so a given file always gives
// the same triangles), validate the result (tstn/geometry/validate_mesh.h) and name the file and line
// of anything malformed. Writers are atomic: a failed write leaves the old file, or none, never half.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

enum class MeshFormat { kObj, kPly, kOff, kStl };

// Picks the format from the extension (.obj, .ply, .off, .stl, any case). Throws tstn::InvalidInput for
// another extension, listing the supported ones.
MeshFormat mesh_format_from_path(const std::filesystem::path& path);
bool is_mesh_path(const std::filesystem::path& path);

struct MeshReadOptions {
  // OBJ only: keep just the faces of this `g` group (for example "body" of MakeHuman's base mesh).
  // Empty keeps every face. Throws tstn::InvalidInput naming the groups present when it is absent.
  std::string group;
  // With a group selected, drop the vertices its faces do not use, keeping the order of the rest.
  bool drop_unreferenced = true;
  // Accept a file with vertices and no faces (a point cloud in PLY, OBJ or OFF). The vertices are
  // still checked. Off: such a file is refused, naming it.
  bool allow_point_cloud = false;
};

// What a reader saw besides the mesh.
struct MeshFile {
  Mesh mesh;
  std::vector<std::string> groups;     // OBJ group names in order of first appearance
  std::vector<int> face_groups;        // OBJ: per triangle, the index in `groups` of the first name
                                       // of its `g` statement, or -1 before any; empty otherwise
  Eigen::Index polygons_split = 0;     // faces with more than three corners that were triangulated
  Eigen::Index degenerate_faces = 0;   // see validate_mesh
  Eigen::Index file_vertices = 0;      // vertices in the file, before any group selection
  Vertices normals;                    // PLY with nx, ny, nz: #V by 3 as written; empty otherwise
};

MeshFile read_mesh_file(const std::filesystem::path& path, const MeshReadOptions& options = {});
// The same from bytes already in memory; `name` stands for the file in messages.
MeshFile parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name,
                    const MeshReadOptions& options = {});
// Same as read_mesh_file(path, options).mesh.
Mesh read_mesh(const std::filesystem::path& path, const MeshReadOptions& options = {});

enum class PlyEncoding { kBinary, kAscii };

// A named per-vertex value, such as an error field.
struct VertexScalar {
  std::string name;        // the PLY property's name ("quality" is what MeshLab shows)
  Eigen::VectorXd values;  // #V
};

struct MeshWriteOptions {
  // PLY only; binary is little-endian. Coordinates are written as doubles in PLY and as the
  // shortest decimal that reads back exactly in the text formats, so every round trip is exact.
  PlyEncoding ply_encoding = PlyEncoding::kBinary;
  // PLY only: per-vertex colours, #V by 3 in [0, 1] (clamped), written as uchar red green blue; and
  // per-vertex values, each written as `property float NAME`. Empty: none.
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_colours;
  std::vector<VertexScalar> vertex_scalars;
  std::string comment = "written by tstn";  // PLY only: the header's comment line
};

// Writes the mesh in the format given by the extension, atomically.
// Throws tstn::IoError when the folder does not exist or is not writable, and tstn::InvalidInput
// for vertex attributes of the wrong size or in another format than PLY.
void write_mesh(const std::filesystem::path& path, const Mesh& mesh,
                const MeshWriteOptions& options = {});

}  // namespace tstn::geometry
