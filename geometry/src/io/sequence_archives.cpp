// Whole sequences in one file: an .npz of `vertices` [T, V, 3] float32 and `faces` [F, 3] int32
// (and `fps`), which numpy loads in one line, and a glTF 2.0 binary (.glb) that Blender, three.js
// and any glTF viewer play: one mesh whose morph targets are the frames, with an animation of
// their weights.
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "mesh_formats.h"
#include "sequence_archives.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/npz.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/validate_mesh.h"

namespace tstn::geometry::internal {
namespace {

void check_frames(const MeshSequence& sequence, const std::string& file) {
  if (sequence.frames.empty()) throw InvalidInput("the sequence has no frames to write", {file});
  if (!(sequence.fps > 0) || !std::isfinite(sequence.fps)) {
    throw InvalidInput("the frame rate must be positive and finite, got " + std::to_string(sequence.fps), {file});
  }
  for (long t = 0; t < sequence.num_frames(); ++t) {
    const Vertices& X = sequence.frames[static_cast<std::size_t>(t)];
    if (X.rows() != sequence.num_vertices()) {
      throw InvalidInput("has " + std::to_string(X.rows()) + " vertices, frame 0 " +
                         std::to_string(sequence.num_vertices()), {file, -1, t});
    }
    validate_mesh({X, sequence.F}, {file, -1, t}, false);
  }
}

bool is_integer_dtype(const std::string& dtype) {
  return dtype.size() >= 2 && (dtype[1] == 'i' || dtype[1] == 'u');
}

}  // namespace

MeshSequence read_npz_sequence(const std::filesystem::path& path, double fps) {
  const std::string file = path.string();
  const std::string hint = "an .npz sequence holds 'vertices' [T, V, 3] and 'faces' [F, 3] of integers";
  NpyArray vertices, faces;
  MeshSequence s;
  s.fps = fps;
  {  // the archive's bytes are freed before the frames are built
    const NpzFile npz(path);
    if (!npz.contains("vertices") || !npz.contains("faces")) {
      throw InvalidInput(std::string("has no '") + (npz.contains("vertices") ? "faces" : "vertices") + "' array", {file},
                         hint);
    }
    vertices = npz.array("vertices");
    faces = npz.array("faces");
    if (npz.contains("fps")) {
      const NpyArray rate = npz.array("fps");
      if (rate.size() != 1 || !(rate.values[0] > 0) || !std::isfinite(rate.values[0])) {
        throw InvalidInput("'fps' must be one positive number, got " +
                           (rate.size() == 1 ? std::to_string(rate.values[0]) : "shape " + rate.shape_string()), {file});
      }
      s.fps = rate.values[0];
    }
  }
  const bool one_frame = vertices.shape.size() == 2;
  if (!(vertices.shape.size() == 3 || one_frame) || vertices.shape.back() != 3) {
    throw InvalidInput("'vertices' has shape " + vertices.shape_string() + ", expected (T, V, 3) or (V, 3)", {file}, hint);
  }
  if (vertices.size() == 0 || vertices.shape[one_frame ? 0 : 1] > std::numeric_limits<int>::max()) {
    throw InvalidInput("'vertices' has shape " + vertices.shape_string() + ": no frames or no vertices", {file}, hint);
  }
  if (faces.shape.size() != 2 || faces.shape[1] != 3 || !is_integer_dtype(faces.dtype)) {
    throw InvalidInput("'faces' has shape " + faces.shape_string() + " of " + faces.dtype + ", expected (F, 3) of integers",
                       {file}, hint);
  }
  const std::int64_t T = one_frame ? 1 : vertices.shape[0], V = vertices.shape[one_frame ? 0 : 1];
  s.F.resize(faces.shape[0], 3);
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const double v = faces.values[static_cast<std::size_t>(3 * f + k)];
      if (v < 0 || v >= static_cast<double>(V)) {
        throw InvalidInput("face " + std::to_string(f) + " uses vertex " + std::to_string(static_cast<long long>(v)) +
                           " but the frames have " + std::to_string(V) + " vertices", {file}, hint);
      }
      s.F(f, k) = static_cast<int>(v);
    }
  }
  s.frames.reserve(static_cast<std::size_t>(T));
  for (std::int64_t t = 0; t < T; ++t) {
    Vertices X(V, 3);
    for (Eigen::Index i = 0; i < V; ++i) {
      for (int k = 0; k < 3; ++k) X(i, k) = vertices.values[static_cast<std::size_t>((t * V + i) * 3 + k)];
    }
    validate_mesh({X, s.F}, {file, -1, static_cast<long>(t)}, t == 0);
    s.frames.push_back(std::move(X));
  }
  return s;
}

void write_npz_sequence(const std::filesystem::path& path, const MeshSequence& sequence) {
  const std::string file = path.string();
  check_frames(sequence, file);
  NpyEntry vertices{"vertices", {sequence.num_frames(), sequence.num_vertices(), 3}, "<f4", {}};
  vertices.data.reserve(static_cast<std::size_t>(sequence.num_frames() * sequence.num_vertices() * 3 * 4));
  for (const Vertices& X : sequence.frames) {
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      for (int k = 0; k < 3; ++k) append_little_endian(vertices.data, static_cast<float>(X(i, k)));
    }
  }
  NpyEntry faces{"faces", {sequence.F.rows(), 3}, "<i4", {}};
  for (Eigen::Index f = 0; f < sequence.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) append_little_endian(faces.data, static_cast<std::int32_t>(sequence.F(f, k)));
  }
  NpyEntry fps{"fps", {}, "<f8", {}};
  append_little_endian(fps.data, sequence.fps);
  write_npz(path, {vertices, faces, fps});
}

namespace {

// Appends `bytes` to the one buffer as a view, and an accessor over it; returns the accessor.
int add_accessor(tinygltf::Model& m, const std::string& bytes, int component, int type, std::size_t count,
                 int target, const std::vector<double>& min = {}, const std::vector<double>& max = {}) {
  std::vector<unsigned char>& data = m.buffers[0].data;
  while (data.size() % 4) data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = bytes.size();
  view.target = target;
  data.insert(data.end(), bytes.begin(), bytes.end());
  m.bufferViews.push_back(view);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = min;
  a.maxValues = max;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// Float32 positions with the bounds that glTF requires of every POSITION accessor.
int add_positions(tinygltf::Model& m, const Vertices& X) {
  std::string bytes;
  std::vector<double> lo(3, 0.0), hi(3, 0.0);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float v = static_cast<float>(X(i, k));
      append_little_endian(bytes, v);
      lo[static_cast<std::size_t>(k)] = i == 0 ? v : std::min(lo[static_cast<std::size_t>(k)], static_cast<double>(v));
      hi[static_cast<std::size_t>(k)] = i == 0 ? v : std::max(hi[static_cast<std::size_t>(k)], static_cast<double>(v));
    }
  }
  return add_accessor(m, bytes, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, static_cast<std::size_t>(X.rows()),
                      TINYGLTF_TARGET_ARRAY_BUFFER, lo, hi);
}

}  // namespace

void write_glb_sequence(const std::filesystem::path& path, const MeshSequence& sequence) {
  const std::string file = path.string();
  check_frames(sequence, file);
  // glTF's binary container counts its bytes in 32 bits, and tinygltf does not check: refuse what
  // would not fit (positions and targets, indices, and T x (T - 1) weights).
  const double T = static_cast<double>(sequence.num_frames());
  const double size = 12.0 * T * static_cast<double>(sequence.num_vertices()) + 12.0 * static_cast<double>(sequence.F.rows()) +
                       4.0 * T * T + (1 << 20);
  if (size > 4.0e9) {
    throw InvalidInput("a .glb of " + std::to_string(sequence.num_frames()) + " frames of " +
                       std::to_string(sequence.num_vertices()) + " vertices would pass glTF's 4 GiB", {file},
                       "write fewer frames (every n-th), or an .npz");
  }
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "tstn";
  m.buffers.resize(1);
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] = add_positions(m, sequence.frames[0]);
  std::string indices;
  for (Eigen::Index f = 0; f < sequence.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) append_little_endian(indices, static_cast<std::uint32_t>(sequence.F(f, k)));
  }
  primitive.indices = add_accessor(m, indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                   static_cast<std::size_t>(sequence.F.size()), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  // Frame t > 0 is morph target t - 1: its displacement from frame 0.
  const std::size_t targets = sequence.frames.size() - 1;
  for (std::size_t t = 1; t < sequence.frames.size(); ++t) {
    primitive.targets.push_back({{"POSITION", add_positions(m, sequence.frames[t] - sequence.frames[0])}});
  }
  tinygltf::Mesh mesh;  // unnamed: glTF names must be UTF-8, and a file name need not be
  mesh.primitives.push_back(primitive);
  mesh.weights.assign(targets, 0.0);
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  m.nodes.push_back(node);
  m.scenes.push_back({});
  m.scenes[0].nodes = {0};
  m.defaultScene = 0;
  if (targets > 0) {
    // One key a frame, each weighting only its own target, linearly in between.
    std::string times, weights;
    for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
      append_little_endian(times, static_cast<float>(static_cast<double>(t) / sequence.fps));
      for (std::size_t k = 0; k < targets; ++k) append_little_endian(weights, static_cast<float>(k + 1 == t ? 1.0 : 0.0));
    }
    const double end = static_cast<double>(targets) / sequence.fps;
    tinygltf::AnimationSampler sampler;
    sampler.input = add_accessor(m, times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, sequence.frames.size(),
                                 0, {0.0}, {static_cast<float>(end)});
    sampler.output = add_accessor(m, weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR,
                                  sequence.frames.size() * targets, 0);
    sampler.interpolation = "LINEAR";
    tinygltf::Animation animation;
    animation.name = "frames";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    animation.channels.push_back(channel);
    m.animations.push_back(animation);
  }
  m.buffers[0].uri.clear();
  std::ostringstream out;
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToStream(&m, out, false, true)) throw IoError("tinygltf could not encode the scene", {file});
  const std::string bytes = out.str();
  write_file_atomically(path, [&bytes](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

}  // namespace tstn::geometry::internal

namespace tstn::geometry {

bool is_npz_mesh_sequence(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const NpzFile npz(path);
  return npz.contains("vertices") && npz.contains("faces");
}

}  // namespace tstn::geometry
