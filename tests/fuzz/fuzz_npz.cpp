// Fuzz target: the .npz reader on arbitrary bytes: the directory, then every entry's array.
#include "fuzz_target.h"
#include "tstn/geometry/io/npz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors([&] {
    const tstn::geometry::NpzFile npz(tstn::fuzz::bytes_of(data, size), "fuzz.npz");
    for (const auto& key : npz.keys()) {
      tstn::fuzz::expect_only_tstn_errors([&] { npz.array(key); });
    }
  });
}
