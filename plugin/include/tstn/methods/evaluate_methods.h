// The evaluation protocol (tstn/evaluation/protocol/evaluation_protocol.h) with registered
// methods: what `tstn evaluate` runs, for a host program. A column is "[LABEL=]NAME[:MODEL]", or
// "truth" for the ground truth measured against itself.
#pragma once

#include <string>
#include <vector>

#include "tstn/evaluation/protocol/evaluation_protocol.h"
#include "tstn/methods/registry.h"

namespace tstn {

struct MethodSpec {
  std::string label;  // the column's header
  std::string spec;   // "NAME" or "NAME:MODEL", or "truth"
};

// "[LABEL=]NAME[:MODEL]". The label may itself hold '=' ("T=4=tstn:t4.pt"): the spec starts after
// the first '=' that a registered name (or "truth") follows. Throws tstn::InvalidInput otherwise.
MethodSpec parse_method_spec(const std::string& text);

// The methods evaluated when none is named (those with MethodInfo::in_default_table).
std::vector<MethodSpec> default_method_specs();

// A column that creates the method at its preparation and gives it each case, with what its
// metadata asks for: the source's rest mesh, and the protocol's body parts.
eval::ProtocolMethod protocol_method(const MethodSpec& spec, const eval::EvaluationProtocol& protocol,
                                     MethodOptions options = {});

// One table of the protocol over registered methods, with the yardsticks (MethodInfo::is_yardstick)
// added after them when not named.
eval::EvaluationResult evaluate_methods(const eval::EvaluationProtocol& protocol, const std::string& title,
                                        const std::vector<MethodSpec>& methods, const MethodOptions& options = {});

}  // namespace tstn
