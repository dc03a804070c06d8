#include "tstn/geometry/core/version.h"

namespace tstn {

std::string_view version() { return TSTN_VERSION; }

}  // namespace tstn
