#include "tstn/methods/evaluate_methods.h"

#include <algorithm>
#include <memory>

#include "tstn/geometry/core/error.h"

namespace tstn {
namespace {

constexpr const char* kTruth = "truth";

bool names_method(const std::string& name) {
  const auto names = method_names();
  return name == kTruth || std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

MethodSpec parse_method_spec(const std::string& text) {
  for (auto eq = text.find('='); eq != std::string::npos; eq = text.find('=', eq + 1)) {
    const std::string rest = text.substr(eq + 1);
    if (eq > 0 && names_method(rest.substr(0, rest.find(':')))) return {text.substr(0, eq), rest};
  }
  if (text.find('=') != std::string::npos) {
    throw InvalidInput("method \"" + text + "\" should read LABEL=NAME[:MODEL] with NAME one of " +
                       method_name_list());
  }
  return {text.substr(0, text.find(':')), text};
}

std::vector<MethodSpec> default_method_specs() {
  std::vector<MethodSpec> specs;
  for (const auto& m : registered_methods()) {
    if (m.in_default_table) specs.push_back({m.name, m.name});
  }
  return specs;
}

eval::ProtocolMethod protocol_method(const MethodSpec& spec, const eval::EvaluationProtocol& protocol,
                                     MethodOptions options) {
  eval::ProtocolMethod column;
  column.label = spec.label;
  column.description = spec.spec;
  if (spec.spec == kTruth) return column;  // no transfer: the truth itself
  options.part_labels = protocol.part_labels();
  options.part_parents = protocol.part_parents();
  if (!options.smoothing) options.smoothing = 0.0;  // the tables measure networks unsmoothed unless asked
  // Shared by the two callables: created and prepared once, at the column's start.
  auto method = std::make_shared<TransferMethod::Ptr>();
  column.prepare = [method, spec, options] {
    *method = create_method_from_spec(spec.spec, options);
    (*method)->prepare();
  };
  column.transfer = [method](const eval::TransferCase& c) {
    TransferMethod& m = **method;
    if (m.uses_source_rest()) m.set_source_rest(c.source_rest);
    TransferResult result = m.transfer(c.identity, c.motion);
    return eval::TransferPrediction{std::move(result.sequence), std::move(result.timings.frame_seconds)};
  };
  return column;
}

eval::EvaluationResult evaluate_methods(const eval::EvaluationProtocol& protocol, const std::string& title,
                                        const std::vector<MethodSpec>& methods, const MethodOptions& options) {
  std::vector<eval::ProtocolMethod> columns;
  for (const auto& m : methods) columns.push_back(protocol_method(m, protocol, options));
  // Every table shows what copying an input unchanged scores.
  for (const auto& info : registered_methods()) {
    const bool named = std::any_of(methods.begin(), methods.end(), [&info](const MethodSpec& m) {
      return m.spec.substr(0, m.spec.find(':')) == info.name;
    });
    if (info.is_yardstick && !named) columns.push_back(protocol_method({info.name, info.name}, protocol, options));
  }
  return protocol.run(title, columns);
}

}  // namespace tstn
