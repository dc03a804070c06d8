// The one-file sequence formats behind sequence_io.h: .npz (read and written) and .glb (written).
#pragma once

#include <filesystem>

#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::geometry::internal {

// `fps` is used when the file has no `fps` entry.
MeshSequence read_npz_sequence(const std::filesystem::path& path, double fps);
void write_npz_sequence(const std::filesystem::path& path, const MeshSequence& sequence);
void write_glb_sequence(const std::filesystem::path& path, const MeshSequence& sequence);

}  // namespace tstn::geometry::internal
