#include "test_paths.h"

namespace tstn::test {

const char* source_dir() { return TSTN_SOURCE_DIR; }
const char* shared_data_default() { return TSTN_SHARED_DATA_DEFAULT; }

}  // namespace tstn::test
