// What the dataset writer and reader share: the manifest's JSON form, file names and checksums.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "tstn/geometry/dataset/dataset.h"

namespace tstn::geometry::internal {

inline constexpr const char* kDatasetSchema = "tstn-dataset/1";

// FNV-1a, 64 bits, as 16 hex digits: cheap, and enough to tell a changed file.
std::string fnv1a64(std::string_view bytes);

nlohmann::json spec_to_json(const DatasetSpec& spec);
// Throws tstn::InvalidInput naming `file` and the offending key.
DatasetSpec spec_from_json(const nlohmann::json& j, const std::string& file);

// Throws tstn::InvalidInput, naming `file`, unless `name` is a plain file-name stem: 1 to 96
// characters of A-Z, a-z, 0-9, '_', '-' and '.', not starting with '.'. Identity and motion names
// become file names inside the dataset folder, so nothing else may reach the file system.
void check_plain_name(const std::string& name, const char* what, const std::string& file);
// Whether `relative` is a file name the dataset writer uses: faces.i32, or rest/NAME.f32 or
// seq/NAME.f32 with a plain NAME.
bool is_dataset_file(const std::string& relative);

// A manifest number where a whole number in [lo, hi] is meant: nlohmann's get<int> truncates 501.9,
// wraps 4294967304 to 8 and -1 to 2^64 - 1, and casts 1e300 with undefined behaviour. Throws
// tstn::InvalidInput naming `file` and `key` for a non-number, a fraction or a value out of range.
std::int64_t whole_number(const nlohmann::json& j, const std::string& key, std::int64_t lo, std::int64_t hi,
                          const std::string& file);
// The same for the unsigned 64-bit seed, 0 to 2^64 - 1.
std::uint64_t unsigned_number(const nlohmann::json& j, const std::string& key, const std::string& file);
// A finite number in [lo, hi] (1e308 made non-finite frames).
double finite_number(const nlohmann::json& j, const std::string& key, double lo, double hi, const std::string& file);

std::string rest_file(const IdentitySpec& identity);
std::string sequence_file(const IdentitySpec& identity, const MotionSpec& motion);

}  // namespace tstn::geometry::internal
