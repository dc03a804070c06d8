// The error hierarchy of tstn (docs/design.md, Errors).
// Errors a caller can fix are thrown as a subclass of tstn::Error. Each names what is wrong, where
// (file, line of the input, frame index) and what to do; what() joins them into one readable line.
#pragma once

#include <stdexcept>
#include <string>

namespace tstn {

// Where in the input an error was found. Unset fields are empty or negative.
struct ErrorLocation {
  std::string file;  // path of the offending file, as given by the caller
  long line = -1;    // 1-based line of a text file, or -1
  long frame = -1;   // 0-based frame of a sequence, or -1
};

class Error : public std::runtime_error {
 public:
  // reason: what is wrong; hint: what the user can do about it (may be empty).
  Error(std::string reason, ErrorLocation where = {}, std::string hint = {});

  const std::string& reason() const noexcept { return reason_; }
  const ErrorLocation& where() const noexcept { return where_; }
  const std::string& hint() const noexcept { return hint_; }

 private:
  std::string reason_;
  ErrorLocation where_;
  std::string hint_;
};

// The input (a file, a mesh, an argument) is malformed or inconsistent.
class InvalidInput : public Error {
  using Error::Error;
};

// A file could not be opened, read or written; a connection or a process (data-parallel ranks,
// their workers) could not be made, or was lost.
class IoError : public Error {
  using Error::Error;
};

// A model (body model, network checkpoint) is missing, corrupt or does not match the data.
class ModelError : public Error {
  using Error::Error;
};

// Runs f(); an InvalidInput it throws is rethrown with `frame` added to where it happened, for
// per-frame work over a sequence.
template <typename F>
decltype(auto) at_frame(long frame, F&& f) {
  try {
    return f();
  } catch (const InvalidInput& e) {
    ErrorLocation where = e.where();
    where.frame = frame;
    throw InvalidInput(e.reason(), where, e.hint());
  }
}

namespace internal {
// "file:line: frame N: reason. hint" with the unset parts left out.
std::string format_error(const std::string& reason, const ErrorLocation& where,
                         const std::string& hint);
}  // namespace internal

}  // namespace tstn
