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

std::string rest_file(const IdentitySpec& identity);
std::string sequence_file(const IdentitySpec& identity, const MotionSpec& motion);

}  // namespace tstn::geometry::internal
