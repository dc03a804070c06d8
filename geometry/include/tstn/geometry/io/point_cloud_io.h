// Reading point clouds in PCL's PCD format (v0.7 and v0.6; DATA ascii, binary and binary_compressed),
// so that a scan saved by a PCL pipeline comes in without linking PCL. Fields x, y, z are required;
// normal_x, normal_y, normal_z are read when all three are there; other fields are skipped.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

struct PointCloudFile {
  Vertices points;                   // #P by 3, metres as written
  Vertices normals;                  // #P by 3 when the file has normals; empty otherwise
  Eigen::Index dropped_points = 0;   // points with a NaN or infinite coordinate (PCL's "invalid"
                                     // points of organised clouds), left out of `points`
};

// Whether the extension is .pcd (any case).
bool is_point_cloud_path(const std::filesystem::path& path);

// Throws tstn::InvalidInput naming the file and the header line of anything malformed, and for a
// cloud with no finite point.
PointCloudFile read_pcd(const std::filesystem::path& path);
// The same from bytes in memory; `name` stands for the file in messages.
PointCloudFile parse_pcd(std::string_view bytes, const std::string& name);

}  // namespace tstn::geometry
