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

std::string rest_file(const IdentitySpec& identity);
std::string sequence_file(const IdentitySpec& identity, const MotionSpec& motion);

}  // namespace tstn::geometry::internal
