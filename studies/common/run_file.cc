#include "studies/common/run_file.h"

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "granular/common/status_macros.h"
#include "granular/io/hdf5_writer.h"
#include "granular/io/run_metadata.h"
#include "granular/sim/study_config.h"
#include "studies/common/version.h"

namespace granular {

absl::Status WriteRunFile(const std::string& path, const proto::Study& study,
                          const std::string& config_text, const RunRecord& record,
                          const std::map<std::string, double>& observables) {
  RunMetadata metadata;
  metadata.study_name = study.name();
  metadata.config_text = config_text;
  metadata.seed = study.seed();
  metadata.project_version = kProjectVersion;
  metadata.dimension = study.dimension();
  // Re-analysis reads these back: at StrCat's six digits k_n lost 1.6e-6 of itself and moved a
  // re-read observable in its sixth digit; %.17g gives the double back.
  metadata.extra["time_step_s"] = absl::StrFormat("%.17g", record.info.time_step);
  metadata.extra["normal_stiffness_n_per_m"] =
      absl::StrFormat("%.17g", record.info.normal_stiffness);
  metadata.extra["mean_diameter_m"] = absl::StrFormat("%.17g", record.info.mean_diameter);
  PutStageRecords(study, record, metadata);
  ASSIGN_OR_RETURN(RunWriter writer, RunWriter::Create(path, metadata));
  RETURN_IF_ERROR(record.frames.ForEachFrom(
      0, [&](const Snapshot& frame) { return writer.AppendFrame(frame); }));
  const TimeSeries& series = record.time_series;
  for (size_t k = 0; k < series.times.size(); ++k) {
    std::vector<std::pair<std::string, double>> values;
    for (size_t n = 0; n < series.names.size(); ++n) {
      values.emplace_back(series.names[n], series.samples[k][n]);
    }
    RETURN_IF_ERROR(writer.AppendTimeSeriesSample(series.times[k], values));
  }
  RETURN_IF_ERROR(writer.WriteScalarResults(observables));
  return writer.Finish();
}

absl::StatusOr<proto::Study> StudyForRun(const RunReader& reader, const std::string& config_path) {
  if (config_path.empty()) return ParseStudy(reader.metadata().config_text, reader.path());
  return LoadStudy(config_path);
}

absl::StatusOr<RunRecord> ReadRunRecord(const RunReader& reader, const proto::Study& study) {
  RunRecord record;
  auto extra = [&](const std::string& key) -> absl::StatusOr<double> {
    const auto it = reader.metadata().extra.find(key);
    double value = 0.0;
    if (it == reader.metadata().extra.end() || !absl::SimpleAtod(it->second, &value)) {
      return absl::DataLossError(absl::StrCat(reader.path(), ": metadata lacks '", key, "'"));
    }
    return value;
  };
  ASSIGN_OR_RETURN(record.info.mean_diameter, extra("mean_diameter_m"));
  ASSIGN_OR_RETURN(record.info.normal_stiffness, extra("normal_stiffness_n_per_m"));
  ASSIGN_OR_RETURN(record.info.time_step, extra("time_step_s"));
  GetStageRecords(study, reader.metadata(), record);
  std::vector<FrameStamp> stamps;
  for (int i = 0; i < reader.frame_count(); ++i) {
    ASSIGN_OR_RETURN(const FrameStamp stamp, reader.ReadFrameStamp(i));
    stamps.push_back(stamp);
  }
  record.frames = FrameStore::FromLoader(std::move(stamps), [&reader](int64_t index) {
    return reader.ReadFrame(static_cast<int>(index));
  });
  ASSIGN_OR_RETURN(record.time_series.times, reader.ReadTimeSeries("time"));
  // In the runner's column order, which analyses index by position (the file lists names sorted).
  record.time_series.names = RunTimeSeriesNames();
  record.time_series.samples.assign(record.time_series.times.size(),
                                    std::vector<double>(record.time_series.names.size()));
  for (size_t n = 0; n < record.time_series.names.size(); ++n) {
    ASSIGN_OR_RETURN(const std::vector<double> values,
                     reader.ReadTimeSeries(record.time_series.names[n]));
    if (values.size() != record.time_series.times.size()) {
      return absl::DataLossError(absl::StrCat(reader.path(), ": time series '",
                                              record.time_series.names[n], "' has ",
                                              values.size(), " samples, 'time' has ",
                                              record.time_series.times.size()));
    }
    for (size_t k = 0; k < values.size(); ++k) record.time_series.samples[k][n] = values[k];
  }
  return record;
}

}  // namespace granular
