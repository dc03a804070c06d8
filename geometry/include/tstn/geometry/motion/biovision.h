// Biovision Hierarchy (BVH) motion files: reading with any rotation channel order and a unit scale
// (CMU files are in their own units, see kCmuUnit), and writing for round trips and export.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "tstn/geometry/motion/motion.h"

namespace tstn::geometry {

// One CMU mocap length unit in metres: (1/0.45) inch, per the CMU FAQ.
inline constexpr double kCmuUnit = 0.0254 / 0.45;

struct BiovisionReadOptions {
  double metres_per_unit = 1.0;  // scale of OFFSET and position channels (kCmuUnit for CMU files)
};

// Throws tstn::IoError for a missing file and tstn::InvalidInput, naming the line, for a syntax
// error, a frame line with the wrong number of values, or a file that ends early.
Motion read_biovision(const std::filesystem::path& path, const BiovisionReadOptions& options = {});
// The same from text already in memory; `name` stands for the file in messages.
Motion parse_biovision(std::string_view text, const std::string& name, const BiovisionReadOptions& options = {});

struct BiovisionWriteOptions {
  double metres_per_unit = 1.0;  // the written file's unit
};

// Writes ZYX rotation channels (as CMU does) and root position channels, atomically.
void write_biovision(const std::filesystem::path& path, const Motion& motion,
               const BiovisionWriteOptions& options = {});

}  // namespace tstn::geometry
