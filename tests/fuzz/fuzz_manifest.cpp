// Fuzz target: the dataset manifest reader on arbitrary text.
#include "fuzz_target.h"
#include "tstn/geometry/dataset/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors(
      [&] { tstn::geometry::parse_dataset_spec(tstn::fuzz::bytes_of(data, size), "fuzz/manifest.json"); });
}
