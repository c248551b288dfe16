#include "analysis/table/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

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

absl::Status Table::WriteCsv(const std::string& path) const {
  std::ofstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot open '", path, "' for writing"));
  file << ToCsv();
  if (!file) return absl::InternalError(absl::StrCat("failed writing '", path, "'"));
  return absl::OkStatus();
}

}  // namespace granular::analysis
