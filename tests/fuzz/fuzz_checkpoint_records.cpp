// Fuzz target: the check of a checkpoint's zip records and the tensors its pickles declare
// (tstn/network/model/internal/checkpoint_records.h), which runs before libtorch reads the file and
// needs no libtorch itself; and the same bytes as a TorchScript code record.
#include "fuzz_target.h"
#include "tstn/network/model/internal/checkpoint_records.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = tstn::fuzz::bytes_of(data, size);
  tstn::fuzz::expect_only_tstn_errors(
      [&] { tstn::network::internal::check_checkpoint_code(bytes, "code/__torch__.py", "fuzz.pt"); });
  return tstn::fuzz::expect_only_tstn_errors(
      [&] { tstn::network::internal::check_checkpoint_records(bytes, "fuzz.pt"); });
}
