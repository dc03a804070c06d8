// Fuzz target: the PCD reader (tstn/geometry/io/point_cloud_io.h) on arbitrary bytes.
#include "fuzz_target.h"
#include "tstn/geometry/io/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors([&] { tstn::geometry::parse_pcd(tstn::fuzz::bytes_of(data, size), "fuzz.pcd"); });
}
