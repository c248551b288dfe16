// table.h -- the result tables of granular_analyze: named columns of optional numbers, printed
// aligned for a terminal or written as CSV. An undefined value (std::nullopt) prints as "-" in
// the aligned form and as an empty field in CSV; a table never holds NaN.
#ifndef ANALYSIS_TABLE_TABLE_H_
#define ANALYSIS_TABLE_TABLE_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace granular::analysis {

class Table {
 public:
  explicit Table(std::vector<std::string> columns) : columns_(std::move(columns)) {}

  // Reads what ToCsv writes: a header line, then one line per row of numbers, an empty field
  // meaning undefined. `source` names the text in errors (a path). InvalidArgument for an empty
  // text, a duplicated column name, a row with another field count, or a field that is not a
  // finite number (each error names the source, line and column).
  static absl::StatusOr<Table> FromCsv(absl::string_view text, absl::string_view source);

  // A row must have one value per column (checked; a mismatch is a programming error).
  void AddRow(std::vector<std::optional<double>> values);

  const std::vector<std::string>& columns() const { return columns_; }
  size_t row_count() const { return rows_.size(); }
  // The values of column `name`, one per row; NotFound (listing the columns) if absent.
  absl::StatusOr<std::vector<std::optional<double>>> Column(absl::string_view name) const;

  // Columns padded to a common width, values with 6 significant digits.
  std::string ToAligned() const;
  // Header line then one line per row, values with 17 significant digits (round-trip exact).
  std::string ToCsv() const;
  // Written to `<path>.tmp` and renamed, so `path` is either absent or complete.
  absl::Status WriteCsv(const std::string& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::optional<double>>> rows_;
};

}  // namespace granular::analysis

#endif  // ANALYSIS_TABLE_TABLE_H_
