// The network methods in a build whose methods have no network (the sanitized build, TSTN_SANITIZE): the
// registry keeps its entries and metadata, and creating one says why it cannot run.
#include "network_method.h"

#include "tstn/geometry/core/error.h"

namespace tstn::internal {

TransferMethod::Ptr make_network_method(bool single_frame, const MethodOptions&) {
  throw ModelError(std::string("the ") + (single_frame ? "npt" : "tstn") + " method needs libtorch, which this build leaves out",
                   {}, "use a build without TSTN_SANITIZE");
}

}  // namespace tstn::internal
