// Reading and writing mesh sequences. A sequence on disk is one of:
//  - a folder: every .obj/.ply/.off/.stl file in it, in natural order (frame_2 before frame_10);
//  - a printf pattern such as `walk/frame_%04d.obj`: frames 0, 1, 2, ... (or from `first_index`)
//    until the first missing number;
//  - a list file (.txt or .lst): one mesh path per line, relative to the list's folder; blank lines
//    and lines starting with '#' are ignored, except a `# fps <rate>` line, which sets the rate;
//  - an .npz archive: `vertices` [T, V, 3] (or [V, 3] for one frame) of floats, `faces` [F, 3] of
//    integers and optionally `fps`, which numpy.load reads in one line (written as float32, int32);
//  - a glTF 2.0 binary (.glb), written only: one mesh whose morph targets are frames 1 to T-1 as
//    displacements from frame 0, and an animation "frames" of their weights, one key a frame, that
//    Blender's importer and glTF viewers play. Its weights take T x (T-1) floats.
// Every frame must have the first frame's vertex count and faces; a frame that differs is refused
// with an error naming the frame and its file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::geometry {

enum class SequenceSourceKind { kFolder, kPattern, kList, kNpz, kGlb };

// Decides how a sequence path is meant: a pattern if it contains a '%' conversion, a list if it
// ends in .txt or .lst, an archive if it ends in .npz or .glb, a folder otherwise.
SequenceSourceKind sequence_source_kind(const std::string& source);
// True when `source` names a sequence rather than a single mesh file.
bool is_sequence_source(const std::string& source);
// True for an existing .npz file with `vertices` and `faces` arrays: a mesh sequence rather than an
// AMASS motion's poses (which may carry vertices, but no faces).
bool is_npz_mesh_sequence(const std::filesystem::path& path);

struct SequenceReadOptions {
  double fps = 30.0;        // frame rate when the source does not state one (frames per second)
  int first_index = 0;      // pattern sources: the first frame number tried
  MeshReadOptions mesh;     // applied to every frame
};

struct SequenceFile {
  MeshSequence sequence;
  std::vector<std::filesystem::path> frame_paths;  // the file each frame came from
};

SequenceFile read_sequence_file(const std::string& source, const SequenceReadOptions& options = {});
MeshSequence read_sequence(const std::string& source, const SequenceReadOptions& options = {});

struct SequenceWriteOptions {
  // Folder and list targets: the file name pattern of the frames, inside the folder or beside the
  // list. Its extension picks the format.
  std::string frame_pattern = "frame_%04d.ply";
  int first_index = 0;  // number given to the first frame
  MeshWriteOptions mesh;
};

// Writes the frames (and, for a list target, the list with its `# fps` line) and returns the
// frame paths; an .npz or .glb target is one file, and its path is returned once. Each file is
// written atomically; if any frame fails, the files this call already
// wrote are removed again, so a failed write leaves no partial sequence behind.
std::vector<std::filesystem::path> write_sequence(const std::string& target,
                                                  const MeshSequence& sequence,
                                                  const SequenceWriteOptions& options = {});

// Expands a printf pattern with one integer conversion (%d, %4d, %04d, ...). Throws
// tstn::InvalidInput when the pattern has none, more than one, or another conversion.
std::string format_frame_pattern(const std::string& pattern, long index);

}  // namespace tstn::geometry
