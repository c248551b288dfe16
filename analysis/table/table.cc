#include "analysis/table/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "granular/io/atomic_file.h"

namespace granular::analysis {
namespace {

std::string Format(const std::optional<double>& value, int digits, const char* missing) {
  if (!value.has_value() || !std::isfinite(*value)) return missing;
  return absl::StrFormat("%.*g", digits, *value);
}

}  // namespace

void Table::AddRow(std::vector<std::optional<double>> values) {
  if (values.size() != columns_.size()) {
    std::fprintf(stderr, "Table::AddRow: %zu values for %zu columns\n", values.size(),
                 columns_.size());
    std::abort();
  }
  rows_.push_back(std::move(values));
}

std::string Table::ToAligned() const {
  std::vector<size_t> widths;
  for (const std::string& column : columns_) widths.push_back(column.size());
  std::vector<std::vector<std::string>> cells;
  for (const auto& row : rows_) {
    std::vector<std::string> line;
    for (size_t c = 0; c < row.size(); ++c) {
      line.push_back(Format(row[c], 6, "-"));
      widths[c] = std::max(widths[c], line.back().size());
    }
    cells.push_back(std::move(line));
  }
  std::string out;
  for (size_t c = 0; c < columns_.size(); ++c) {
    absl::StrAppend(&out, absl::StrFormat("%*s", static_cast<int>(widths[c]) + 2, columns_[c]));
  }
  out += "\n";
  for (const auto& line : cells) {
    for (size_t c = 0; c < line.size(); ++c) {
      absl::StrAppend(&out, absl::StrFormat("%*s", static_cast<int>(widths[c]) + 2, line[c]));
    }
    out += "\n";
  }
  return out;
}

std::string Table::ToCsv() const {
  std::string out = absl::StrJoin(columns_, ",") + "\n";
  for (const auto& row : rows_) {
    std::vector<std::string> fields;
    for (const std::optional<double>& value : row) fields.push_back(Format(value, 17, ""));
    absl::StrAppend(&out, absl::StrJoin(fields, ","), "\n");
  }
  return out;
}

absl::StatusOr<Table> Table::FromCsv(absl::string_view text, absl::string_view source) {
  std::vector<absl::string_view> lines = absl::StrSplit(text, '\n');
  while (!lines.empty() && absl::StripAsciiWhitespace(lines.back()).empty()) lines.pop_back();
  if (lines.empty()) return absl::InvalidArgumentError(absl::StrCat(source, ": empty table"));
  std::vector<std::string> columns;
  std::set<std::string> seen;
  for (absl::string_view name : absl::StrSplit(absl::StripAsciiWhitespace(lines[0]), ',')) {
    std::string column(absl::StripAsciiWhitespace(name));
    if (column.empty() || !seen.insert(column).second) {
      return absl::InvalidArgumentError(absl::StrCat(
          source, ":1: column name '", column, "' is empty or repeated"));
    }
    columns.push_back(std::move(column));
  }
  Table table(columns);
  for (size_t line = 1; line < lines.size(); ++line) {
    std::vector<absl::string_view> fields =
        absl::StrSplit(absl::StripAsciiWhitespace(lines[line]), ',');
    if (fields.size() != columns.size()) {
      return absl::InvalidArgumentError(absl::StrCat(source, ":", line + 1, ": ", fields.size(),
                                                     " fields, the header has ", columns.size()));
    }
    std::vector<std::optional<double>> row;
    for (size_t c = 0; c < fields.size(); ++c) {
      const absl::string_view field = absl::StripAsciiWhitespace(fields[c]);
      if (field.empty()) {
        row.push_back(std::nullopt);
        continue;
      }
      double value = 0.0;
      if (!absl::SimpleAtod(field, &value) || !std::isfinite(value)) {
        return absl::InvalidArgumentError(absl::StrCat(source, ":", line + 1, ": column '",
                                                       columns[c], "' = '", field,
                                                       "' is not a finite number"));
      }
      row.push_back(value);
    }
    table.AddRow(std::move(row));
  }
  return table;
}

absl::StatusOr<std::vector<std::optional<double>>> Table::Column(absl::string_view name) const {
  for (size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c] != name) continue;
    std::vector<std::optional<double>> values;
    values.reserve(rows_.size());
    for (const auto& row : rows_) values.push_back(row[c]);
    return values;
  }
  return absl::NotFoundError(
      absl::StrCat("no column '", name, "' (columns: ", absl::StrJoin(columns_, ", "), ")"));
}

absl::Status Table::WriteCsv(const std::string& path) const {
  return WriteFileAtomically(path, ToCsv());
}

}  // namespace granular::analysis
