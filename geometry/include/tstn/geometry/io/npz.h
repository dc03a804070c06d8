// NumPy .npy arrays and .npz archives, read for real: the zip container (stored or deflated
// entries, zip64 sizes), .npy headers of versions 1 to 3, bool/int/uint/float dtypes of either byte
// order, and C or Fortran order. SMPL-family models and AMASS motions come in this format. Written:
// stored (uncompressed) archives of little-endian arrays, which numpy.load reads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tstn::geometry {

struct NpyArray {
  std::vector<std::int64_t> shape;
  std::vector<double> values;  // C (row-major) order, converted to double
  std::string dtype;           // as the header states it, e.g. "<f8"

  std::int64_t size() const;
  std::string shape_string() const;  // "(6890, 3)"
};

// Parses one .npy file's bytes; `where` names it in errors. Throws tstn::InvalidInput for a bad
// magic, header, unsupported dtype (strings and objects are refused by name) or a short payload.
NpyArray parse_npy(const std::string& bytes, const std::string& where);
// The same, keeping at most the first `max_rows` along the first axis (-1: all): the bytes need
// hold only those rows of a C-order array.
NpyArray parse_npy_rows(const std::string& bytes, const std::string& where, std::int64_t max_rows);

class NpzFile {
 public:
  // Reads the archive's directory. Throws tstn::IoError for a missing file and
  // tstn::InvalidInput for one that is not a zip archive.
  explicit NpzFile(const std::filesystem::path& path);
  // The same from an archive's bytes in memory; `name` stands for the file in messages.
  NpzFile(std::string bytes, const std::filesystem::path& name);
  ~NpzFile();

  const std::filesystem::path& path() const;
  // Keys without the ".npy" suffix, in archive order.
  std::vector<std::string> keys() const;
  bool contains(const std::string& key) const;
  // Throws tstn::InvalidInput naming the file and key when the key is missing (listing those
  // present) or its data is corrupt.
  NpyArray array(const std::string& key) const;
  // At most the first `max_rows` along the first axis (-1: all). Of a deflated C-order entry only
  // the header and those rows are inflated, so memory follows the rows asked for, not the file.
  NpyArray leading_rows(const std::string& key, std::int64_t max_rows) const;
  // The array as a matrix, checking its shape: `rows`/`cols` of -1 accept any size. A 1-D array is
  // a column. Throws tstn::InvalidInput naming the key, its shape and the expected one.
  // With max_rows >= 0, only the first max_rows rows are read, and `rows` is checked against those.
  Eigen::MatrixXd matrix(const std::string& key, Eigen::Index rows, Eigen::Index cols, std::int64_t max_rows = -1) const;
  // A 3-D array (d0, d1, d2) flattened to (d0 * d1) x d2, checking each extent (-1: any).
  Eigen::MatrixXd tensor3(const std::string& key, Eigen::Index d0, Eigen::Index d1, Eigen::Index d2) const;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
};

// One array to write: `data` holds the raw little-endian values in C order, whose element type
// `dtype` names ("<f4", "<f8", "<i4", "<i8").
struct NpyEntry {
  std::string key;                  // without ".npy"
  std::vector<std::int64_t> shape;  // {} for a scalar
  std::string dtype;
  std::string data;
};

// A .npz archive of the entries, stored without compression. Throws tstn::InvalidInput when an
// entry's data does not hold its shape, or the archive would pass 4 GiB (no zip64 is written).
std::string format_npz(const std::vector<NpyEntry>& entries, const std::string& name);
// The same written atomically to `path` (tstn/geometry/core/atomic_file.h).
void write_npz(const std::filesystem::path& path, const std::vector<NpyEntry>& entries);

}  // namespace tstn::geometry
