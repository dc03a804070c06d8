// ResultsTable: the Markdown that docs/results.md quotes, and the CSV that spreadsheets read back.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tstn/evaluation/report/table.h"
#include "tstn/geometry/core/error.h"
#include "test_support.h"

namespace tstn::eval {
namespace {

ResultsTable two_by_two() {
  ResultsTable t("Table 1", {"dt", "a,\"b\""}, {"Train", "Val"},
                 {{"RMSD", "cm", 2, true}, {"contact F1", "", 3, false}});
  t.set(0, 0, 0, 1.0 / 3.0);
  t.set(0, 0, 1, 2.25);
  t.set(0, 1, 0, 12.0);
  // (0, 1, 1) stays NaN: n/a
  t.set(1, 0, 0, 0.5);
  t.set(1, 0, 1, 0.25);
  t.set(1, 1, 0, 1.0);
  t.set(1, 1, 1, 0.0);
  t.add_note("a note");
  return t;
}

TEST(ResultsTable, MarkdownHasOneColumnPerMethodAndSplitWithTheRowsPrecision) {
  const std::string md = two_by_two().markdown();
  EXPECT_EQ(md,
            "**Table 1**\n\n"
            "| metric | dt Train | dt Val | a,\"b\" Train | a,\"b\" Val |\n"
            "|---|---:|---:|---:|---:|\n"
            "| RMSD (cm) ↓ | 0.33 | 2.25 | 12.00 | n/a |\n"
            "| contact F1 ↑ | 0.500 | 0.250 | 1.000 | 0.000 |\n"
            "\na note\n");
}

// A minimal RFC 4180 reader: fields split on commas outside quotes, doubled quotes unescaped.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(ResultsTable, CsvHoldsEveryCellAtFullPrecisionAndQuotesWhatNeedsIt) {
  const ResultsTable t = two_by_two();
  const auto rows = parse_csv(t.csv());
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 2);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"metric", "unit", "method", "split", "value"}));
  std::size_t i = 1;
  for (std::size_t r = 0; r < 2; ++r) {
    for (std::size_t m = 0; m < 2; ++m) {
      for (std::size_t s = 0; s < 2; ++s, ++i) {
        ASSERT_EQ(rows[i].size(), 5u) << i;
        EXPECT_EQ(rows[i][0], t.rows()[r].metric);
        EXPECT_EQ(rows[i][1], t.rows()[r].unit);
        EXPECT_EQ(rows[i][2], t.methods()[m]);  // a,"b" comes back whole
        EXPECT_EQ(rows[i][3], t.splits()[s]);
        const double v = t.get(r, m, s);
        if (std::isnan(v)) {
          EXPECT_EQ(rows[i][4], "");
        } else {
          EXPECT_EQ(std::stod(rows[i][4]), v) << rows[i][4];  // bit for bit: 17 digits
        }
      }
    }
  }
}

TEST(ResultsTable, CellsOutOfRangeAreRefused) {
  ResultsTable t = two_by_two();
  EXPECT_THROW(t.set(2, 0, 0, 1.0), InvalidInput);
  EXPECT_THROW(t.set(0, 2, 0, 1.0), InvalidInput);
  EXPECT_THROW(t.get(0, 0, 2), InvalidInput);
  EXPECT_TRUE(std::isnan(t.get(0, 1, 1)));
}

}  // namespace
}  // namespace tstn::eval
