// A checkpoint file's zip records and the tensors its pickles declare, checked before libtorch reads
// them. libtorch 1.13 sizes a storage by the element count the pickle declares, not by the record
// behind it, and builds each tensor with whatever sizes, strides and offset the pickle says: a
// 46 KB record declared as 16M elements was read far past its end (issue 29, defects 6 and 7).
// Needs no libtorch, so that it can be fuzzed on its own.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tstn::network::internal {

struct CheckpointRecordsReport {
  int pickles = 0;   // data.pkl and constants.pkl records scanned
  int storages = 0;  // distinct storage records they name
  int tensors = 0;   // tensors rebuilt from them
  int code_records = 0;  // TorchScript code records checked here (the stored ones)
  // The deflated code records, by their name in the archive without its folder ("code/__torch__.py"),
  // for the caller to inflate (through libtorch's reader) and check with check_checkpoint_code.
  std::vector<std::string> deflated_code;
};

// Checks a checkpoint's bytes (a libtorch zip archive):
// - every record is stored, not compressed, and lies inside the file;
// - every pickle uses only the opcodes libtorch's unpickler reads, and ends;
// - every storage names a record under its pickle's folder that holds at least the bytes it declares;
// - every tensor's offset, sizes and strides stay inside its storage.
// - every stored TorchScript code record passes check_checkpoint_code.
// Throws tstn::ModelError naming `file` and the record, tensor or opcode at fault.
CheckpointRecordsReport check_checkpoint_records(const std::string& bytes, const std::string& file);

// Checks a TorchScript code record (code/*.py): tstn's checkpoints declare classes of attributes
// only (`class Module(Module):`, `__parameters__ = [...]`, `__buffers__ = [...]`, `name : Type`),
// never a method. libtorch compiles whatever a file declares, and its unpickler calls a class's
// `__setstate__` where the pickle builds an object through it, so a `def`, or any other line, is
// refused before libtorch sees it. Throws
// tstn::ModelError naming `file`, the record and the line.
void check_checkpoint_code(std::string_view code, const std::string& record, const std::string& file);

}  // namespace tstn::network::internal
