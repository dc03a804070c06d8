// Fuzz target: the STL reader, binary and ASCII (tstn/geometry/io/mesh_io.h) on arbitrary bytes.
#include "fuzz_target.h"
#include "tstn/geometry/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors([&] {
    tstn::geometry::parse_mesh(tstn::fuzz::bytes_of(data, size), tstn::geometry::MeshFormat::kStl, "fuzz.stl");
  });
}
