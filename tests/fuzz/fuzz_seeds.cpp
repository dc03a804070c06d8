// Writes the fuzz targets' seed corpora, valid files of each format, into OUT/<target>/:
//   fuzz_seeds OUT
// libFuzzer mutates them into the bad files the readers must refuse by name.
#include <cstdint>
#include <filesystem>
#include <iostream>

#include "npz_writer.h"
#include "small_dataset.h"
#include "torch_pickle.h"
#include "test_support.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/network/model/checkpoint_info.h"

namespace fs = std::filesystem;
using namespace tstn;

namespace {

// OBJ, PLY (both encodings, with colours and a scalar), OFF and STL.
void write_mesh_seeds(const fs::path& out) {
  const geometry::Mesh cube = geometry::make_cube(), sphere = geometry::make_icosphere(1);
  geometry::write_mesh(out / "obj" / "cube.obj", cube);
  test::write_text(out / "obj" / "groups.obj",
                   "# quads, groups, negative indices\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
                   "g a b\nf 1 2 3 4\ng b\nf -1 -2 -3\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 5/1/1\n");
  geometry::write_mesh(out / "ply" / "cube_binary.ply", cube);
  geometry::MeshWriteOptions ascii;
  ascii.ply_encoding = geometry::PlyEncoding::kAscii;
  geometry::write_mesh(out / "ply" / "cube_ascii.ply", cube, ascii);
  geometry::MeshWriteOptions coloured;
  coloured.vertex_colours = Eigen::MatrixXd::Constant(sphere.V.rows(), 3, 0.5);
  coloured.vertex_scalars = {{"quality", Eigen::VectorXd::LinSpaced(sphere.V.rows(), 0, 1)}};
  geometry::write_mesh(out / "ply" / "sphere_heat.ply", sphere, coloured);
  geometry::write_mesh(out / "off" / "cube.off", cube);
  geometry::write_mesh(out / "stl" / "cube.stl", cube);
  test::write_text(out / "stl" / "tri.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                             "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  test::write_text(out / "off" / "coff.off", "COFF\n# comment\n4 2 0\n0 0 0 255 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1 2 9 9 9\n");
}

// PCD in its three encodings, and the shapes of issue 29's defect 13.
void write_pcd_seeds(const fs::path& out) {
  const std::string pcd_header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
      "COUNT 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";
  test::write_text(out / "pcd" / "ascii.pcd", pcd_header + "DATA ascii\n0 0 1 0 0 1\nnan nan nan 0 1 0\n");
  const float values[12] = {0, 0, 1, 0, 0, 1, 0.5f, 2, 3, 1, 0, 0};
  test::write_text(out / "pcd" / "binary.pcd", pcd_header + "DATA binary\n" + std::string(reinterpret_cast<const char*>(values), 48));
  // binary_compressed: one LZF literal run of the 48 bytes of columns, in two parts of 32 and 16.
  std::string columns;
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i < 2; ++i) columns.append(reinterpret_cast<const char*>(&values[6 * i + k]), 4);
  }
  const std::string lzf = std::string(1, '\x1f') + columns.substr(0, 32) + std::string(1, '\x0f') + columns.substr(32);
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), 48u};
  test::write_text(out / "pcd" / "compressed.pcd",
                   pcd_header + "DATA binary_compressed\n" + std::string(reinterpret_cast<const char*>(sizes), 8) + lzf);
  // The shapes of issue 29's defect 13, which the target had not found: a wide field (COUNT 4096,
  // SIZE 8) over many points, compressed, and an ascii count far beyond its lines.
  const std::string wide = "VERSION 0.7\nFIELDS x y z pad\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 4096\nPOINTS 30\n";
  const std::uint32_t wide_sizes[2] = {static_cast<std::uint32_t>(lzf.size()), 30u * (12u + 4096u * 8u)};
  test::write_text(out / "pcd" / "wide_compressed.pcd",
                   wide + "DATA binary_compressed\n" + std::string(reinterpret_cast<const char*>(wide_sizes), 8) + lzf);
  test::write_text(out / "pcd" / "many_ascii.pcd",
                   "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 3000\nDATA ascii\n1 2 3\n4 5 6\n");
}

// Biovision, npy and npz.
void write_motion_and_array_seeds(const fs::path& out) {
  const std::string hierarchy =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT LeftUpLeg\n  {\n    OFFSET 1 -1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "    End Site\n    {\n      OFFSET 0 -2 0\n    }\n  }\n}\n";
  test::write_text(out / "biovision" / "two_joints.bvh",
                   hierarchy + "MOTION\nFrames: 2\nFrame Time: 0.0333333\n0 1 0 0 0 0 10 20 30\n0 1 0.1 5 0 0 12 18 30\n");
  test::NpyOut a{"a", {2, 3}, {1, 2, 3, 4, 5, 6}};
  test::NpyOut f{"f", {3, 2}, {1, 2, 3, 4, 5, 6}, "<f4", true};
  test::NpyOut i{"i", {4}, {1, -2, 3, 4}, "<i4"};
  test::write_text(out / "npy" / "f8.npy", test::npy_bytes(a));
  test::write_text(out / "npy" / "f4_fortran.npy", test::npy_bytes(f));
  test::write_text(out / "npy" / "i4.npy", test::npy_bytes(i));
  test::write_npz(out / "npz" / "stored.npz", {a, i}, false);
  test::write_npz(out / "npz" / "deflated.npz", {a, f}, true);
}

void write_manifest_seed(const fs::path& out) {
  // A real manifest, from a tiny generated dataset.
  const fs::path scratch = out / ".scratch";
  const geometry::DatasetPlanOptions plan = test::small_plan(2, 1, {"walk"}, 2);
  geometry::generate_dataset(geometry::plan_dataset(plan), scratch, {}, /*replace=*/true);
  fs::copy_file(scratch / "manifest.json", out / "manifest" / "manifest.json", fs::copy_options::overwrite_existing);
  fs::remove_all(scratch);
}

// Checkpoint metadata and record archives.
void write_checkpoint_seeds(const fs::path& out) {
  network::CheckpointInfo info;
  info.network.num_vertices = 962;
  info.network.width = 128;
  info.body = "procedural:1000";
  info.checksum = "8b2f6a1c0d9e4b37";
  info.training_checksum = "5d0c93e1aa7b2f64";
  test::write_text(out / "checkpoint_info" / "meta.txt", network::encode_checkpoint_info(info));
  // Checkpoint archives as libtorch lays them out: a float and a long tensor, views of them, and the
  // shapes of issue 29's defects 6 and 7 (a storage past its record, a far offset and stride).
  const std::vector<test::ZipOut> records = {{"archive/data/0", std::string(24, '\1'), {}, false},
                                             {"archive/data/1", std::string(96, '\2'), {}, false}};
  std::vector<test::PickledTensor> tensors = {{"FloatStorage", "0", 6, 0, {2, 3}, {3, 1}},
                                              {"LongStorage", "1", 12, 0, {4, 3}, {3, 1}}};
  const fs::path ck = out / "checkpoint_records";
  test::write_text(ck / "two.pt", test::checkpoint_zip(test::tensors_pickle(tensors), records));
  auto view = tensors;
  view[1].sizes = {3, 4};
  view[1].strides = {1, 3};
  test::write_text(ck / "transposed.pt", test::checkpoint_zip(test::tensors_pickle(view), records));
  auto far = tensors;
  far[1].numel = 16 * 1024 * 1024;
  far[1].offset = 4096;
  far[0].strides = {65536, 1};
  test::write_text(ck / "far.pt", test::checkpoint_zip(test::tensors_pickle(far), records));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUT\n";
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* t : {"obj", "ply", "off", "stl", "pcd", "biovision", "npy", "npz", "manifest", "checkpoint_info",
                        "checkpoint_records"}) {
    fs::create_directories(out / t);
  }
  write_mesh_seeds(out);
  write_pcd_seeds(out);
  write_motion_and_array_seeds(out);
  write_manifest_seed(out);
  write_checkpoint_seeds(out);
  std::cout << "seeds in " << out.string() << "\n";
  return 0;
}
