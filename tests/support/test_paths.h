// Where the tests find the source tree and ../shared/data. Only test_paths.cpp is compiled with the
// paths (TSTN_SOURCE_DIR, TSTN_SHARED_DATA_DEFAULT), so that no other test source changes with the
// clone's folder and ccache serves a second clone of the same commit (cmake/TstnCompiler.cmake).
#pragma once

namespace tstn::test {

const char* source_dir();           // the repository's root
const char* shared_data_default();  // ../shared/data beside it

}  // namespace tstn::test
