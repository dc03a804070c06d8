// Results tables in the paper's layout: methods in columns with a Train and a Val value each,
// metrics in rows; written as Markdown, CSV and JSON.
#pragma once

#include <string>
#include <vector>

namespace tstn::eval {

struct TableRow {
  std::string metric;     // "HDF"
  std::string unit;       // "cm"
  int precision = 2;      // decimals printed
  bool lower_is_better = true;
};

class ResultsTable {
 public:
  ResultsTable(std::string title, std::vector<std::string> methods, std::vector<std::string> splits,
               std::vector<TableRow> rows);

  // Value of a metric for a method and split; NaN (the default) prints as "n/a".
  void set(std::size_t row, std::size_t method, std::size_t split, double value);
  double get(std::size_t row, std::size_t method, std::size_t split) const;
  // A free-text line printed under the Markdown table (notes, wall times).
  void add_note(std::string note) { notes_.push_back(std::move(note)); }

  std::string markdown() const;
  std::string csv() const;   // metric,unit,method,split,value
  std::string json() const;  // {"title", "methods", "splits", "rows": [{metric, unit, values: {method: {split: v}}}], "notes"}

  const std::vector<std::string>& methods() const { return methods_; }
  const std::vector<std::string>& splits() const { return splits_; }
  const std::vector<TableRow>& rows() const { return rows_; }

 private:
  std::string title_;
  std::vector<std::string> methods_, splits_;
  std::vector<TableRow> rows_;
  std::vector<double> values_;
  std::vector<std::string> notes_;
};

}  // namespace tstn::eval
