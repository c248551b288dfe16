#include "studies/sim2real/measurements.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "google/protobuf/text_format.h"

namespace granular::sim2real {
namespace {

constexpr const char* kHeader[] = {"observable", "condition", "coordinate",
                                   "value",      "uncertainty", "split"};
constexpr int kColumns = 6;

absl::StatusOr<std::string> ReadText(const std::string& path) {
  std::ifstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot read '", path, "'"));
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

}  // namespace

const char* SplitName(Split split) {
  return split == Split::kCalibration ? "calibration" : "validation";
}

absl::StatusOr<std::vector<Measurement>> ParseMeasurementCsv(const std::string& text,
                                                             const std::string& source_name) {
  std::vector<Measurement> rows;
  bool header_seen = false;
  int line_number = 0;
  for (absl::string_view raw : absl::StrSplit(text, '\n')) {
    ++line_number;
    absl::string_view line = absl::StripAsciiWhitespace(raw);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields = absl::StrSplit(line, ',');
    for (std::string& f : fields) f = std::string(absl::StripAsciiWhitespace(f));
    const std::string where = absl::StrCat(source_name, ":", line_number);
    if (static_cast<int>(fields.size()) != kColumns) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": expected ", kColumns, " comma-separated fields, got ",
                       fields.size()));
    }
    if (!header_seen) {
      for (int c = 0; c < kColumns; ++c) {
        if (fields[c] != kHeader[c]) {
          return absl::InvalidArgumentError(absl::StrCat(
              where, ": header column ", c + 1, " must be '", kHeader[c], "', got '", fields[c],
              "' (header: observable,condition,coordinate,value,uncertainty,split)"));
        }
      }
      header_seen = true;
      continue;
    }
    Measurement m;
    m.observable = fields[0];
    m.condition = fields[1];
    if (m.observable.empty()) return absl::InvalidArgumentError(absl::StrCat(where, ": empty observable"));
    if (!fields[2].empty()) {
      m.has_coordinate = true;
      if (!absl::SimpleAtod(fields[2], &m.coordinate) || !std::isfinite(m.coordinate))
        return absl::InvalidArgumentError(absl::StrCat(where, ": coordinate '", fields[2], "' is not a number"));
    }
    if (!absl::SimpleAtod(fields[3], &m.value) || !std::isfinite(m.value))
      return absl::InvalidArgumentError(absl::StrCat(where, ": value '", fields[3], "' is not a number"));
    if (!absl::SimpleAtod(fields[4], &m.uncertainty) || !(m.uncertainty > 0.0))
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": uncertainty must be a number > 0, got '", fields[4], "'"));
    if (fields[5] == "calibration") {
      m.split = Split::kCalibration;
    } else if (fields[5] == "validation") {
      m.split = Split::kValidation;
    } else {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": split must be 'calibration' or 'validation', got '", fields[5], "'"));
    }
    rows.push_back(m);
  }
  if (!header_seen) return absl::InvalidArgumentError(absl::StrCat(source_name, ": no header line"));
  if (rows.empty()) return absl::InvalidArgumentError(absl::StrCat(source_name, ": no data rows"));
  return rows;
}

std::string SidecarPath(const std::string& csv_path) {
  std::string stem = csv_path;
  if (absl::EndsWith(stem, ".csv")) stem.resize(stem.size() - 4);
  return stem + ".sidecar.pbtxt";
}

absl::StatusOr<MeasurementSet> LoadMeasurements(const std::string& csv_path) {
  MeasurementSet set;
  auto text = ReadText(csv_path);
  if (!text.ok()) return text.status();
  auto rows = ParseMeasurementCsv(*text, csv_path);
  if (!rows.ok()) return rows.status();
  set.rows = std::move(*rows);
  const std::string sidecar_path = SidecarPath(csv_path);
  auto sidecar_text = ReadText(sidecar_path);
  if (!sidecar_text.ok()) return sidecar_text.status();
  if (!google::protobuf::TextFormat::ParseFromString(*sidecar_text, &set.sidecar)) {
    return absl::InvalidArgumentError(absl::StrCat(sidecar_path, ": not a MeasurementSidecar text proto"));
  }
  std::set<std::string> declared;
  for (const auto& o : set.sidecar.observables()) declared.insert(o.name());
  for (const Measurement& m : set.rows) {
    if (declared.count(m.observable) == 0) {
      return absl::InvalidArgumentError(absl::StrCat(csv_path, ": observable '", m.observable,
                                                     "' is not declared in ", sidecar_path));
    }
  }
  return set;
}

std::string FormatMeasurementCsv(const std::vector<Measurement>& rows) {
  std::string out = "observable,condition,coordinate,value,uncertainty,split\n";
  for (const Measurement& m : rows) {
    absl::StrAppend(&out, m.observable, ",", m.condition, ",",
                    m.has_coordinate ? absl::StrFormat("%.6g", m.coordinate) : "", ",",
                    absl::StrFormat("%.8g", m.value), ",", absl::StrFormat("%.6g", m.uncertainty),
                    ",", SplitName(m.split), "\n");
  }
  return out;
}

}  // namespace granular::sim2real
