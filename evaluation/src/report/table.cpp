#include "tstn/evaluation/report/table.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tstn/geometry/core/error.h"

namespace tstn::eval {
namespace {

std::string format(double v, int precision) {
  if (std::isnan(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

ResultsTable::ResultsTable(std::string title, std::vector<std::string> methods, std::vector<std::string> splits,
                           std::vector<TableRow> rows)
    : title_(std::move(title)), methods_(std::move(methods)), splits_(std::move(splits)), rows_(std::move(rows)),
      values_(rows_.size() * methods_.size() * splits_.size(), std::numeric_limits<double>::quiet_NaN()) {}

void ResultsTable::set(std::size_t row, std::size_t method, std::size_t split, double value) {
  if (row >= rows_.size() || method >= methods_.size() || split >= splits_.size()) {
    throw InvalidInput("results table cell out of range");
  }
  values_[(row * methods_.size() + method) * splits_.size() + split] = value;
}

double ResultsTable::get(std::size_t row, std::size_t method, std::size_t split) const {
  if (row >= rows_.size() || method >= methods_.size() || split >= splits_.size()) {
    throw InvalidInput("results table cell out of range");
  }
  return values_[(row * methods_.size() + method) * splits_.size() + split];
}

std::string ResultsTable::markdown() const {
  std::ostringstream s;
  if (!title_.empty()) s << "**" << title_ << "**\n\n";
  s << "| metric |";
  for (const auto& m : methods_) {
    for (const auto& sp : splits_) s << " " << m << " " << sp << " |";
  }
  s << "\n|---|";
  for (std::size_t i = 0; i < methods_.size() * splits_.size(); ++i) s << "---:|";
  s << "\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    s << "| " << rows_[r].metric << (rows_[r].unit.empty() ? "" : " (" + rows_[r].unit + ")")
      << (rows_[r].lower_is_better ? " ↓" : " ↑") << " |";
    for (std::size_t m = 0; m < methods_.size(); ++m) {
      for (std::size_t sp = 0; sp < splits_.size(); ++sp) s << " " << format(get(r, m, sp), rows_[r].precision) << " |";
    }
    s << "\n";
  }
  for (const auto& note : notes_) s << "\n" << note << "\n";
  return s.str();
}

std::string ResultsTable::csv() const {
  std::ostringstream s;
  s << "metric,unit,method,split,value\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (std::size_t m = 0; m < methods_.size(); ++m) {
      for (std::size_t sp = 0; sp < splits_.size(); ++sp) {
        const double v = get(r, m, sp);
        s << csv_field(rows_[r].metric) << "," << csv_field(rows_[r].unit) << "," << csv_field(methods_[m]) << ","
          << csv_field(splits_[sp]) << ",";
        if (!std::isnan(v)) s << std::setprecision(17) << v;
        s << "\n";
      }
    }
  }
  return s.str();
}

std::string ResultsTable::json() const {
  nlohmann::json j;
  j["title"] = title_;
  j["methods"] = methods_;
  j["splits"] = splits_;
  j["rows"] = nlohmann::json::array();
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    nlohmann::json row{{"metric", rows_[r].metric}, {"unit", rows_[r].unit}, {"lower_is_better", rows_[r].lower_is_better}};
    for (std::size_t m = 0; m < methods_.size(); ++m) {
      for (std::size_t sp = 0; sp < splits_.size(); ++sp) {
        const double v = get(r, m, sp);
        row["values"][methods_[m]][splits_[sp]] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
      }
    }
    j["rows"].push_back(row);
  }
  j["notes"] = notes_;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";  // labels may not be UTF-8
}

}  // namespace tstn::eval
