// What every fuzz target shares: the input as bytes, and the rule that a reader may only fail with
// a tstn::Error (a message naming the input). Anything else escaping it, a crash, a hang, a leak or
// undefined behaviour under the sanitizers, is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::fuzz {

inline std::string bytes_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `read` and swallows the errors the reader is meant to throw.
template <typename F>
int expect_only_tstn_errors(F&& read) {
  try {
    read();
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace tstn::fuzz
