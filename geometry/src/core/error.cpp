#include "tstn/geometry/core/error.h"

#include <utility>

namespace tstn {

namespace internal {
std::string format_error(const std::string& reason, const ErrorLocation& where,
                         const std::string& hint) {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line >= 0) out += ":" + std::to_string(where.line);
    out += ": ";
  }
  if (where.frame >= 0) out += "frame " + std::to_string(where.frame) + ": ";
  out += reason;
  if (!hint.empty()) out += ". " + hint;
  return out;
}
}  // namespace internal

Error::Error(std::string reason, ErrorLocation where, std::string hint)
    : std::runtime_error(internal::format_error(reason, where, hint)),
      reason_(std::move(reason)),
      where_(std::move(where)),
      hint_(std::move(hint)) {}

}  // namespace tstn
