// Pickles in the layout libtorch 1.13 writes tensors (protocol 2, _rebuild_tensor_v2 of a persistent
// storage), and a checkpoint archive of them, built by hand: the checkpoint record check is tested
// and fuzzed against bytes of known shape, hostile ones included, without libtorch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "zip_writer.h"

namespace tstn::test {

struct PickledTensor {
  std::string storage = "FloatStorage";  // torch.<storage>
  std::string key = "0";                 // its record: archive/data/<key>
  std::int64_t numel = 0;                // the storage's declared elements
  std::int64_t offset = 0;
  std::vector<std::int64_t> sizes, strides;
};

namespace pickle {
inline void integer(std::string& p, std::int64_t v) {
  if (v >= INT32_MIN && v <= INT32_MAX) {
    p += 'J';
    for (int k = 0; k < 4; ++k) p += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * k)) & 0xff);
  } else {
    p += '\x8a';
    p += '\x08';
    for (int k = 0; k < 8; ++k) p += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * k)) & 0xff);
  }
}
inline void text(std::string& p, const std::string& s) {
  p += 'X';
  for (int k = 0; k < 4; ++k) p += static_cast<char>((s.size() >> (8 * k)) & 0xff);
  p += s;
}
inline void ints(std::string& p, const std::vector<std::int64_t>& v) {
  p += '(';
  for (auto x : v) integer(p, x);
  p += 't';
}
}  // namespace pickle

// A tuple of the tensors, as a pickle.
inline std::string tensors_pickle(const std::vector<PickledTensor>& tensors) {
  std::string p = "\x80\x02(";
  for (const auto& t : tensors) {
    p += "ctorch._utils\n_rebuild_tensor_v2\n(";
    p += "(";
    pickle::text(p, "storage");
    p += "ctorch\n" + t.storage + "\n";
    pickle::text(p, t.key);
    pickle::text(p, "cpu");
    pickle::integer(p, t.numel);
    p += "tQ";
    pickle::integer(p, t.offset);
    pickle::ints(p, t.sizes);
    pickle::ints(p, t.strides);
    p += "\x89";
    p += "ccollections\nOrderedDict\n)R";
    p += "tR";
  }
  p += "t.";
  return p;
}

// A checkpoint-shaped archive: archive/data.pkl and the given records (name, bytes).
inline std::string checkpoint_zip(const std::string& pickle, const std::vector<ZipOut>& records) {
  std::vector<ZipOut> entries{{"archive/data.pkl", pickle, {}, false}};
  entries.insert(entries.end(), records.begin(), records.end());
  entries.push_back({"archive/version", "3\n", {}, false});
  return zip_bytes(entries);
}

}  // namespace tstn::test
