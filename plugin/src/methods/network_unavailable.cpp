// The network methods in a build whose methods have no network (the sanitized build, TSTN_SANITIZE,
// and the light front's registry, which hands a network method to tstn-full before it is created):
// the registry keeps its entries and metadata, and creating one or reading a checkpoint says why it
// cannot run.
#include "network_method.h"

#include "tstn/geometry/core/error.h"
#include "tstn/methods/default_model.h"

namespace tstn::internal {

TransferMethod::Ptr make_network_method(bool single_frame, const MethodOptions&) {
  throw ModelError(std::string("the ") + (single_frame ? "npt" : "tstn") + " method needs libtorch, which this build leaves out",
                   {}, "use a build without TSTN_SANITIZE (tstn-full, not the light tstn front)");
}

}  // namespace tstn::internal

namespace tstn {

ModelBody model_body(const std::string& checkpoint) {
  throw ModelError("reading a network checkpoint needs libtorch, which this build leaves out", {checkpoint},
                   "use a build without TSTN_SANITIZE, or run it with tstn-full");
}

int configure_network_runtime(int) { return 1; }

}  // namespace tstn
