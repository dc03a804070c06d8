// A scan to fit the body template to: a triangle mesh in its own topology and vertex order, or a
// point cloud, in metres. It comes from an OBJ, PLY or OFF mesh, a PLY or PCD cloud (with or without
// normals), or a host's own arrays (the CGAL and PCL adapters).
#pragma once

#include <filesystem>
#include <string>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

struct Scan {
  Vertices points;       // #P by 3 positions, metres
  Faces faces;           // #F by 3 triangles; no rows for a point cloud
  Vertices normals;      // #P by 3 unit normals: a mesh's angle-weighted vertex normals, a cloud's own or
                         // estimated ones (a zero row: none could be had)
  bool oriented = true;  // false when a cloud's normals were estimated: their sign is unknown
  std::string name;      // where it came from, for messages
  bool is_point_cloud() const { return faces.rows() == 0; }
};

struct ScanReadOptions {
  double scale = 1.0;         // multiplies every coordinate: 0.001 reads a scan in millimetres
  int normal_neighbours = 12; // clouds without normals: neighbours of the local plane fit
};

// Reads .obj, .ply, .off (a mesh, or vertices alone: a cloud) or .pcd. Throws tstn::InvalidInput
// naming the file for anything malformed, an unsupported extension, or a non-positive scale.
Scan read_scan(const std::filesystem::path& path, const ScanReadOptions& options = {});

// A mesh scan: its vertex normals are computed. Throws tstn::InvalidInput (validate_mesh).
Scan make_scan(const Mesh& mesh, const std::string& name = "scan");

// A cloud scan. normals  #P by 3, or empty: rows that are empty or zero are estimated (unoriented).
Scan make_scan(const Vertices& points, const Vertices& normals, const std::string& name = "point cloud",
               int normal_neighbours = 12);

// Unit normals of a cloud by a least-squares plane through each point's k nearest neighbours (the
// eigenvector of the smallest eigenvalue of their covariance, as PCL's NormalEstimation). Their
// sign is arbitrary. points  #P by 3; returns #P by 3.
Vertices estimate_point_normals(const Vertices& points, int neighbours = 12);

}  // namespace tstn::geometry
