// Helpers shared by the tests: scratch folders, small files, the shared data folder, and checks that
// an error has the right type and names the right place.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "test_paths.h"
#include "tstn/geometry/core/error.h"

namespace tstn::test {

// A fresh folder under the system's temporary folder, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    const auto name = "tstn-test-" + std::to_string(rd()) + "-" + std::to_string(rd());
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  // The names of the entries in the folder, sorted, hidden ones included.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ../shared/data beside the repository, or $TSTN_SHARED_DATA; nullopt when it is absent.
inline std::optional<std::filesystem::path> shared_data() {
  const char* env = std::getenv("TSTN_SHARED_DATA");
  const std::filesystem::path p = env ? env : shared_data_default();
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) return p;
  return std::nullopt;
}

// Whether this is the project's CI ($TSTN_CI=1, which .ci/run exports), where ../shared/data is
// always beside the clone: a test that needs it fails there when it is missing, rather than skip and
// stop running unseen (issue 30). The generic $CI is not used: hosted runners set it on their own.
inline bool under_ci() {
  const char* env = std::getenv("TSTN_CI");
  return env != nullptr && std::string(env) == "1";
}

#define TSTN_REQUIRE_SHARED_DATA(var)                                                      \
  const auto var##_opt = ::tstn::test::shared_data();                                      \
  if (!var##_opt && ::tstn::test::under_ci()) {                                            \
    FAIL() << "shared data folder not found (" << ::tstn::test::shared_data_default()     \
           << ") under TSTN_CI=1, where it is always beside the clone";                   \
  }                                                                                        \
  if (!var##_opt) {                                                                        \
    GTEST_SKIP() << "shared data folder not found (" << ::tstn::test::shared_data_default() \
                 << "); set TSTN_SHARED_DATA to run this test";                            \
  }                                                                                        \
  const std::filesystem::path var = *var##_opt

// Runs `f`, expects it to throw exactly ErrorType (or a subclass), and checks that the message
// contains each of `needles`. Returns the message for further checks.
template <typename ErrorType, typename F>
std::string expect_error(F&& f, const std::vector<std::string>& needles) {
  try {
    f();
  } catch (const ErrorType& e) {
    const std::string what = e.what();
    for (const auto& n : needles) {
      EXPECT_NE(what.find(n), std::string::npos) << "message lacks '" << n << "': " << what;
    }
    return what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw the wrong type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

}  // namespace tstn::test
