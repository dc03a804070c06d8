// Whole sequences in one file: .npz read and written, .glb written and read back by tinygltf's own
// loader, and STL meshes.
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <cstring>

#include "npz_writer.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/npz.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {
using test::expect_error;
using test::TempDir;

// An icosphere that breathes and drifts: every frame differs from frame 0.
MeshSequence breathing(int frames) {
  const Mesh sphere = make_icosphere(1);
  MeshSequence s;
  s.F = sphere.F;
  s.fps = 24;
  for (int t = 0; t < frames; ++t) {
    Vertices X = (1.0 + 0.1 * t) * sphere.V;
    X.rowwise() += Eigen::RowVector3d(0.05 * t, 0.0, -0.02 * t);
    s.frames.push_back(X);
  }
  return s;
}

TEST(NpzSequence, RoundTripsAtFloatPrecisionWithItsRateAndIsWhatNumpyReads) {
  TempDir dir;
  const MeshSequence s = breathing(5);
  const auto target = (dir / "walk.npz").string();
  EXPECT_TRUE(is_sequence_source(target));
  EXPECT_EQ(write_sequence(target, s), std::vector<std::filesystem::path>{target});
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"walk.npz"});
  // The library's own npz reader sees numpy's layout: float32 [T, V, 3], int32 [F, 3], a scalar fps.
  const NpzFile npz(target);
  EXPECT_EQ(npz.keys(), (std::vector<std::string>{"vertices", "faces", "fps"}));
  const NpyArray v = npz.array("vertices"), f = npz.array("faces"), fps = npz.array("fps");
  EXPECT_EQ(v.dtype, "<f4");
  EXPECT_EQ(v.shape, (std::vector<std::int64_t>{5, s.num_vertices(), 3}));
  EXPECT_EQ(f.dtype, "<i4");
  EXPECT_EQ(f.shape, (std::vector<std::int64_t>{s.F.rows(), 3}));
  EXPECT_TRUE(fps.shape.empty());
  EXPECT_EQ(fps.values, std::vector<double>{24.0});
  const MeshSequence back = read_sequence(target);
  ASSERT_EQ(back.num_frames(), 5);
  EXPECT_EQ(back.F, s.F);
  EXPECT_EQ(back.fps, 24.0);
  for (std::size_t t = 0; t < 5; ++t) {
    EXPECT_EQ(back.frames[t], s.frames[t].cast<float>().cast<double>()) << t;
  }
  EXPECT_TRUE(is_npz_mesh_sequence(target));
}

TEST(NpzSequence, NumpysOwnLayoutsAreReadAndDamageIsNamed) {
  TempDir dir;
  const Mesh tri = make_icosphere(0);
  std::vector<double> V(tri.V.data(), tri.V.data() + tri.V.size()), F(tri.F.data(), tri.F.data() + tri.F.size());
  // One frame as [V, 3] float64 with uint32 faces, deflated, and no fps: the reader's default rate.
  test::write_npz(dir / "one.npz", {{"vertices", {tri.V.rows(), 3}, V}, {"faces", {tri.F.rows(), 3}, F, "<u4"}}, true);
  SequenceReadOptions o;
  o.fps = 12;
  const MeshSequence one = read_sequence((dir / "one.npz").string(), o);
  ASSERT_EQ(one.num_frames(), 1);
  EXPECT_EQ(one.frames[0], tri.V);
  EXPECT_EQ(one.F, tri.F);
  EXPECT_EQ(one.fps, 12.0);
  // An AMASS motion is not a mesh sequence.
  test::write_npz(dir / "amass.npz", {{"poses", {1, 72}, std::vector<double>(72, 0.0)}}, false);
  EXPECT_FALSE(is_npz_mesh_sequence(dir / "amass.npz"));
  expect_error<InvalidInput>([&] { read_sequence((dir / "amass.npz").string()); }, {"amass.npz", "no 'vertices'", "[T, V, 3]"});
  // Float faces, a face past the vertices, a NaN in frame 1, and a bad shape.
  test::write_npz(dir / "float.npz", {{"vertices", {tri.V.rows(), 3}, V}, {"faces", {tri.F.rows(), 3}, F}}, false);
  expect_error<InvalidInput>([&] { read_sequence((dir / "float.npz").string()); }, {"float.npz", "'faces'", "of integers"});
  std::vector<double> far = F;
  far[7] = static_cast<double>(tri.V.rows());
  test::write_npz(dir / "far.npz", {{"vertices", {tri.V.rows(), 3}, V}, {"faces", {tri.F.rows(), 3}, far, "<i4"}}, false);
  expect_error<InvalidInput>([&] { read_sequence((dir / "far.npz").string()); }, {"far.npz", "face 2 uses vertex 12", "12 vertices"});
  std::vector<double> two = V;
  two.insert(two.end(), V.begin(), V.end());
  two[V.size() + 4] = std::nan("");
  test::write_npz(dir / "nan.npz", {{"vertices", {2, tri.V.rows(), 3}, two}, {"faces", {tri.F.rows(), 3}, F, "<i4"}}, false);
  const std::string e = expect_error<InvalidInput>([&] { read_sequence((dir / "nan.npz").string()); }, {"nan.npz", "vertex 1", "NaN"});
  EXPECT_NE(e.find("frame 1"), std::string::npos) << e;
  test::write_npz(dir / "empty.npz", {{"vertices", {0, 100000, 3}, {}}, {"faces", {tri.F.rows(), 3}, F, "<i4"}}, false);
  expect_error<InvalidInput>([&] { read_sequence((dir / "empty.npz").string()); }, {"empty.npz", "(0, 100000, 3)", "no frames"});
  test::write_npz(dir / "noface.npz", {{"vertices", {tri.V.rows(), 3}, V}}, false);
  EXPECT_FALSE(is_npz_mesh_sequence(dir / "noface.npz"));
  expect_error<InvalidInput>([&] { read_sequence((dir / "noface.npz").string()); }, {"noface.npz", "no 'faces'"});
  test::write_npz(dir / "shape.npz", {{"vertices", {4, 9}, std::vector<double>(36, 0.0)}, {"faces", {tri.F.rows(), 3}, F, "<i4"}}, false);
  expect_error<InvalidInput>([&] { read_sequence((dir / "shape.npz").string()); }, {"shape.npz", "(4, 9)", "(T, V, 3)"});
}

TEST(NpzSequence, AWriteThatFailsLeavesTheOldFile) {
  TempDir dir;
  const auto target = (dir / "a.npz").string();
  write_sequence(target, breathing(2));
  const std::string before = test::read_text(target);
  MeshSequence bad = breathing(3);
  bad.frames[2](0, 0) = std::nan("");
  const std::string e = expect_error<InvalidInput>([&] { write_sequence(target, bad); }, {"a.npz", "NaN"});
  EXPECT_NE(e.find("frame 2"), std::string::npos) << e;
  EXPECT_EQ(test::read_text(target), before);
  MeshSequence no_rate = breathing(2);
  for (double fps : {0.0, std::nan("")}) {
    no_rate.fps = fps;
    expect_error<InvalidInput>([&] { write_sequence(target, no_rate); }, {"a.npz", "frame rate"});
    expect_error<InvalidInput>([&] { write_sequence((dir / "a.glb").string(), no_rate); }, {"a.glb", "frame rate"});
  }
  EXPECT_EQ(test::read_text(target), before);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.npz"});
}

// The glb as tinygltf's loader sees it: one mesh, frame 0 as its positions, frame t as frame 0
// plus morph target t - 1, and one weights key a frame that selects that target alone.
TEST(GlbSequence, TinygltfReadsBackEveryFrameAndItsTime) {
  TempDir dir;
  const MeshSequence s = breathing(4);
  const auto target = (dir / "walk.glb").string();
  write_sequence(target, s);
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&m, &err, &warn, target)) << err;
  EXPECT_TRUE(err.empty()) << err;
  EXPECT_EQ(m.asset.version, "2.0");
  ASSERT_EQ(m.meshes.size(), 1u);
  ASSERT_EQ(m.meshes[0].primitives.size(), 1u);
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  const auto floats = [&](int accessor) {
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const std::size_t n = a.count * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
    std::vector<float> out(n);
    std::memcpy(out.data(), m.buffers[0].data.data() + v.byteOffset + a.byteOffset, n * 4);
    return out;
  };
  const std::vector<float> base = floats(p.attributes.at("POSITION"));
  ASSERT_EQ(p.targets.size(), 3u);
  for (std::size_t t = 0; t < 4; ++t) {
    std::vector<float> frame = base;
    if (t > 0) {
      const std::vector<float> d = floats(p.targets[t - 1].at("POSITION"));
      for (std::size_t i = 0; i < frame.size(); ++i) frame[i] += d[i];
    }
    ASSERT_EQ(frame.size(), static_cast<std::size_t>(s.frames[t].size()));
    for (std::size_t i = 0; i < frame.size(); ++i) {
      EXPECT_NEAR(frame[i], s.frames[t](static_cast<Eigen::Index>(i / 3), static_cast<int>(i % 3)), 1e-6) << t;
    }
  }
  const tinygltf::Accessor& indices = m.accessors[static_cast<std::size_t>(p.indices)];
  EXPECT_EQ(indices.count, static_cast<std::size_t>(s.F.size()));
  EXPECT_EQ(indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  ASSERT_EQ(m.animations.size(), 1u);
  const tinygltf::AnimationSampler& sampler = m.animations[0].samplers[0];
  EXPECT_EQ(m.animations[0].channels[0].target_path, "weights");
  const std::vector<float> times = floats(sampler.input), weights = floats(sampler.output);
  ASSERT_EQ(times.size(), 4u);
  ASSERT_EQ(weights.size(), 4u * 3u);
  for (std::size_t t = 0; t < 4; ++t) {
    EXPECT_FLOAT_EQ(times[t], static_cast<float>(t) / 24.0f);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(weights[t * 3 + k], k + 1 == t ? 1.0f : 0.0f) << t << " " << k;
  }
  // Written only: reading names what can be read.
  expect_error<InvalidInput>([&] { read_sequence(target); }, {"walk.glb", "does not read", ".npz"});
}

TEST(Stl, BinaryRoundTripWeldsCornersAndAsciiIsRead) {
  TempDir dir;
  const Mesh cube = make_cube();
  write_mesh(dir / "cube.stl", cube);
  EXPECT_EQ(std::filesystem::file_size(dir / "cube.stl"), 84u + 50u * static_cast<std::size_t>(cube.F.rows()));
  const MeshFile back = read_mesh_file(dir / "cube.stl");
  EXPECT_EQ(back.mesh.V.rows(), cube.V.rows());  // 36 corners welded into 8 vertices
  EXPECT_EQ(back.file_vertices, 3 * cube.F.rows());
  ASSERT_EQ(back.mesh.F.rows(), cube.F.rows());
  for (Eigen::Index f = 0; f < cube.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(back.mesh.V.row(back.mesh.F(f, k)), cube.V.row(cube.F(f, k)).cast<float>().cast<double>()) << f;
    }
  }
  test::write_text(dir / "tri.stl",
                   "solid one\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
                   "  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n"
                   "   vertex 0 1 0\n  endloop\n endfacet\nendsolid one\n");
  const Mesh two = read_mesh(dir / "tri.stl");
  EXPECT_EQ(two.V.rows(), 4);
  EXPECT_EQ(two.F, (Faces(2, 3) << 0, 1, 2, 1, 3, 2).finished());
  // Two solids in one file (a multi-body export): both are read.
  const std::string facet = " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
                            "  endloop\n endfacet\n";
  test::write_text(dir / "two.stl", "solid a\n" + facet + "endsolid a\nsolid b\n" +
                                        std::string(facet).replace(facet.find("0 1 0"), 5, "0 0 1") + "endsolid b\n");
  EXPECT_EQ(read_mesh(dir / "two.stl").F.rows(), 2);
  test::write_text(dir / "open.stl", "solid a\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                                     " facet normal 0 0 1\n");
  expect_error<InvalidInput>([&] { read_mesh(dir / "open.stl"); }, {"open.stl:6", "inside a facet with 2 vertices"});
  test::write_text(dir / "bad.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n");
  expect_error<InvalidInput>([&] { read_mesh(dir / "bad.stl"); }, {"bad.stl:4", "vertex x y z"});
  test::write_text(dir / "short.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n  endloop\n endfacet\n");
  expect_error<InvalidInput>([&] { read_mesh(dir / "short.stl"); }, {"short.stl:6", "a facet with 1 vertices"});
  std::string truncated = test::read_text(dir / "cube.stl");
  truncated.resize(truncated.size() - 7);
  test::write_text(dir / "cut.stl", truncated);
  expect_error<InvalidInput>([&] { read_mesh(dir / "cut.stl"); }, {"cut.stl", "neither a binary STL", "truncated"});
}

}  // namespace
}  // namespace tstn::geometry
