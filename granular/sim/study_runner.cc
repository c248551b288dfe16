#include "granular/sim/study_runner.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/protobuf/text_format.h"
#include "granular/common/status_macros.h"
#include "granular/sim/checkpoint.h"
#include "granular/sim/proto_vector.h"
#include "granular/sim/recent_rate.h"
#include "granular/sim/restart_config.h"
#include "granular/sim/steady_window.h"

namespace granular {
namespace {

// The smallest multiple of `every` (> 0) above `step`.
int64_t FirstMultipleAfter(int64_t step, int64_t every) { return (step / every + 1) * every; }

using Clock = std::chrono::steady_clock;

// Progress is redrawn at most this often, so printing never costs measurable time.
constexpr double kProgressIntervalSeconds = 1.0;
// Into a log file (stderr not a terminal) a full line per minute: long runs stay traceable
// without filling the log.
constexpr double kLogProgressIntervalSeconds = 60.0;

struct RunnerState {
  int32_t stage = 0;
  int64_t stage_start_step = 0;
};

std::string ConfigText(const proto::Study& study) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(study, &text);
  return text;
}

std::string FormatDuration(double seconds) {
  const int64_t s = static_cast<int64_t>(seconds);
  return absl::StrFormat("%02d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
}

std::vector<double> Sample(const DemSystem& system) {
  const Eigen::Vector3d com = system.CenterOfMass();
  return {system.KineticEnergy(), system.PotentialEnergy(), system.ElasticEnergy(), com.x(),
          com.y(), com.z(), static_cast<double>(system.ContactCount()), system.MaxSpeed()};
}

// The steady stop's window over the time series recorded so far (columns as in Sample()).
std::optional<WindowChange> SteadyChange(const proto::Study& study, const proto::SteadyStop& steady,
                                         const TimeSeries& series) {
  const Eigen::Vector3d axis_point = ToEigen(steady.axis_point_m());
  const Eigen::Vector3d axis = ToEigen(steady.axis());
  const Eigen::Vector3d gravity = ToEigen(study.gravity_m_per_s2());
  const double last = series.times.back();
  size_t first = series.times.size() - 1;
  // One sample at or before the window's start tells TrailingWindowChange the series reaches it.
  while (first > 0 && series.times[first] > last - steady.window_s()) --first;
  std::vector<double> times, tilt, energy;
  for (size_t k = first; k < series.times.size(); ++k) {
    const std::vector<double>& sample = series.samples[k];
    times.push_back(series.times[k]);
    tilt.push_back(TiltAboutAxisDeg(Eigen::Vector3d(sample[3], sample[4], sample[5]), axis_point,
                                    axis, gravity));
    energy.push_back(sample[0]);
  }
  return TrailingWindowChange(times, tilt, energy, steady.window_s());
}

}  // namespace

std::optional<double> StageStartTime(const proto::Study& study, const RunRecord& record,
                                     const std::string& stage_name) {
  for (int i = 0; i < study.stages_size(); ++i) {
    if (study.stages(i).name() != stage_name) continue;
    if (i >= static_cast<int>(record.stage_start_times_s.size())) return std::nullopt;
    return record.stage_start_times_s[i];
  }
  return std::nullopt;
}

absl::StatusOr<double> SamplingStartTime(const proto::Study& study, const RunRecord& record) {
  if (const auto it = study.analysis_parameters().find("sample_start_time_s");
      it != study.analysis_parameters().end()) {
    return it->second;
  }
  if (const std::optional<double> start = StageStartTime(study, record, "sample")) return *start;
  return absl::InvalidArgumentError(
      "the sampling start is unknown: set analysis_parameters[\"sample_start_time_s\"] or give "
      "the study a stage named \"sample\" (and analyse a run that reached it)");
}

void PutStageRecords(const proto::Study& study, const RunRecord& record, RunMetadata& metadata) {
  for (size_t i = 0; i < record.stage_start_times_s.size() &&
                     i < static_cast<size_t>(study.stages_size());
       ++i) {
    const std::string key = absl::StrCat("stage.", study.stages(i).name());
    metadata.extra[key + ".start_time_s"] = absl::StrFormat("%.17g", record.stage_start_times_s[i]);
    if (i < record.stage_end_reasons.size()) {
      metadata.extra[key + ".ended_by"] = record.stage_end_reasons[i];
    }
  }
}

void GetStageRecords(const proto::Study& study, const RunMetadata& metadata, RunRecord& record) {
  record.stage_start_times_s.clear();
  record.stage_end_reasons.clear();
  for (const proto::Stage& stage : study.stages()) {
    const std::string key = absl::StrCat("stage.", stage.name());
    const auto start = metadata.extra.find(key + ".start_time_s");
    double value = 0.0;
    if (start == metadata.extra.end() || !absl::SimpleAtod(start->second, &value)) return;
    record.stage_start_times_s.push_back(value);
    const auto reason = metadata.extra.find(key + ".ended_by");
    record.stage_end_reasons.push_back(reason == metadata.extra.end() ? "" : reason->second);
  }
}

std::string FrameSpoolPath(const std::string& checkpoint_path) {
  return absl::StrCat(checkpoint_path, ".frames");
}

const std::vector<std::string>& RunTimeSeriesNames() {
  static const std::vector<std::string>* const names = new std::vector<std::string>{
      "kinetic_energy_j",   "potential_energy_j", "elastic_energy_j", "center_of_mass_x_m",
      "center_of_mass_y_m", "center_of_mass_z_m", "contact_count",    "max_speed_m_per_s"};
  return *names;
}

absl::StatusOr<RunRecord> RunStudy(const proto::Study& study, const RunOptions& options) {
  ASSIGN_OR_RETURN(BuiltSystem built, BuildSystem(study, options.base_dir, options.threads));
  DemSystem& system = *built.system;
  const double dt = built.info.time_step;

  std::vector<int64_t> stage_steps;
  for (const proto::Stage& stage : study.stages()) stage_steps.push_back(StageStepCount(stage, dt));
  int64_t planned_steps = 0;
  for (int64_t n : stage_steps) planned_steps += n;
  const int64_t frame_every =
      study.output().frame_interval_s() > 0.0
          ? std::max<int64_t>(1, std::llround(study.output().frame_interval_s() / dt))
          : 0;
  const int64_t sample_every =
      study.output().time_series_interval_s() > 0.0
          ? std::max<int64_t>(1, std::llround(study.output().time_series_interval_s() / dt))
          : std::max<int64_t>(1, planned_steps / 100);
  // A restart rebuilds the neighbour lists from the saved positions, and a rebuild reorders the
  // particles, so a checkpoint is taken only on a step that rebuilt anyway: then neither
  // --checkpoint nor the interval changes the trajectory. Once an interval's step is passed the
  // checkpoint waits for the next rebuild; a system that has not rebuilt for a further whole
  // interval (nothing moved half a skin) is made to rebuild, and only such a run depends on the
  // interval.
  const int64_t checkpoint_every = study.output().checkpoint_interval_steps();
  const bool write_checkpoints = !options.checkpoint_path.empty();
  const bool with_contacts = study.output().write_contacts();

  RunRecord record;
  record.info = built.info;
  record.time_series.names = RunTimeSeriesNames();
  RunnerState runner;
  const std::string config_text = ConfigText(study);

  // Wall motions that start with stage `stage`, started at `time` (the stage's start).
  auto start_stage_motions = [&](int32_t stage, double time) {
    const std::string& stage_name = study.stages(stage).name();
    if (stage_name.empty()) return;  // an unset start_stage is empty too and names no stage
    for (const proto::Wall& spec : study.walls()) {
      for (int w = 0; w < static_cast<int>(system.walls().size()); ++w) {
        if (system.walls()[w].name != spec.name()) continue;
        if (spec.has_rotation() && spec.rotation().start_stage() == stage_name) {
          system.StartWallRotation(w, time);
        }
        if (spec.has_translation() && spec.translation().start_stage() == stage_name) {
          system.StartWallTranslation(w, time);
        }
      }
    }
  };
  auto start_stage = [&](int32_t stage) {
    for (const std::string& name : study.stages(stage).remove_walls()) {
      for (int w = 0; w < static_cast<int>(system.walls().size()); ++w) {
        if (system.walls()[w].name == name) system.RemoveWall(w);
      }
    }
    start_stage_motions(stage, system.time());
  };

  if (options.restart) {
    ASSIGN_OR_RETURN(const CheckpointFile checkpoint, ReadCheckpointFile(options.checkpoint_path));
    ByteReader in(checkpoint.payload);
    SystemState state;
    bool ok = GetSystemState(in, state) && in.Get(runner.stage) && in.Get(runner.stage_start_step);
    if (ok) {
      absl::StatusOr<FrameStore> frames =
          FrameStore::ResumeSpool(in, FrameSpoolPath(options.checkpoint_path));
      if (!frames.ok()) {
        return absl::Status(frames.status().code(),
                            absl::StrCat("checkpoint '", options.checkpoint_path,
                                         "': ", frames.status().message()));
      }
      record.frames = *std::move(frames);
    }
    uint64_t sample_count = 0;
    ok = ok && in.GetVector(record.time_series.times) && in.Get(sample_count);
    for (uint64_t k = 0; ok && k < sample_count; ++k) {
      record.time_series.samples.emplace_back();
      ok = in.GetVector(record.time_series.samples.back());
    }
    uint64_t reason_count = 0;
    ok = ok && in.GetVector(record.stage_start_times_s) && in.Get(reason_count);
    for (uint64_t k = 0; ok && k < reason_count; ++k) {
      record.stage_end_reasons.emplace_back();
      ok = in.GetString(record.stage_end_reasons.back());
    }
    if (!ok || !in.at_end()) {
      return absl::DataLossError(
          absl::StrCat("checkpoint '", options.checkpoint_path, "' is corrupt"));
    }
    // The motions of the stages begun before the checkpoint start where they started then,
    // before the restored state is placed (a glued bead's place follows its wall's motion).
    for (size_t k = 0; k < record.stage_start_times_s.size() &&
                       k < static_cast<size_t>(study.stages_size()); ++k) {
      start_stage_motions(static_cast<int32_t>(k), record.stage_start_times_s[k]);
    }
    system.Restore(state);
    if (checkpoint.config_text != config_text) {
      proto::Study written;
      if (!google::protobuf::TextFormat::ParseFromString(checkpoint.config_text, &written)) {
        return absl::DataLossError(absl::StrCat("checkpoint '", options.checkpoint_path,
                                                "': its config does not parse"));
      }
      const CheckpointPosition position{runner.stage,
                                        system.step_count() - runner.stage_start_step, dt};
      const absl::StatusOr<std::vector<std::string>> changes =
          CheckRestartConfig(written, study, position);
      if (!changes.ok()) {
        return absl::Status(changes.status().code(),
                            absl::StrCat("checkpoint '", options.checkpoint_path, "': ",
                                         changes.status().message(), "; refusing to restart"));
      }
      if (!options.quiet) {
        for (const std::string& change : *changes) {
          std::fprintf(stderr, "restart at t = %.6g s: %s\n", system.time(), change.c_str());
        }
      }
    }
  } else {
    if (write_checkpoints) {
      ASSIGN_OR_RETURN(record.frames,
                       FrameStore::CreateSpool(FrameSpoolPath(options.checkpoint_path), false));
    } else if (!options.frame_spool_path.empty()) {
      ASSIGN_OR_RETURN(record.frames, FrameStore::CreateSpool(options.frame_spool_path, true));
    }
    system.Initialize();
    start_stage(0);
    record.stage_start_times_s.push_back(system.time());
    record.stage_end_reasons.emplace_back();
    record.time_series.times.push_back(system.time());
    record.time_series.samples.push_back(Sample(system));
  }

  // The progress line's total: the stages still to run at their full length after the
  // current one's start (a restart may come after a stage that stopped early).
  int64_t eta_total_steps = runner.stage_start_step;
  for (size_t k = runner.stage; k < stage_steps.size(); ++k) eta_total_steps += stage_steps[k];

  auto write_checkpoint = [&]() -> absl::Status {
    ByteWriter out;
    PutSystemState(system.Save(), out);
    out.Put(runner.stage);
    out.Put(runner.stage_start_step);
    RETURN_IF_ERROR(record.frames.PutCheckpoint(out));
    out.PutVector(record.time_series.times);
    out.Put<uint64_t>(record.time_series.samples.size());
    for (const auto& sample : record.time_series.samples) out.PutVector(sample);
    out.PutVector(record.stage_start_times_s);
    out.Put<uint64_t>(record.stage_end_reasons.size());
    for (const std::string& reason : record.stage_end_reasons) out.PutString(reason);
    return WriteCheckpointFile(options.checkpoint_path, config_text, out.bytes());
  };

  // After a restart this is the step the uninterrupted run set when it wrote the checkpoint.
  int64_t checkpoint_due_step =
      checkpoint_every > 0 ? FirstMultipleAfter(system.step_count(), checkpoint_every) : 0;

  const bool terminal = !options.quiet && isatty(STDERR_FILENO);
  const bool progress = !options.quiet;
  const double progress_interval =
      terminal ? kProgressIntervalSeconds : kLogProgressIntervalSeconds;
  const Clock::time_point started = Clock::now();
  Clock::time_point last_report = started;
  const int64_t first_step = system.step_count();
  // The progress line rates the last five minutes, not the run since its start.
  constexpr double kRateWindowSeconds = 300.0;
  RecentRate recent_rate(kRateWindowSeconds);
  recent_rate.Add(0.0, first_step);
  const int32_t free_count = system.free_particle_count();
  int32_t frames_stage = -1;
  for (int i = 0; i < study.stages_size(); ++i) {
    if (study.stages(i).name() == study.output().frames_start_stage()) frames_stage = i;
  }

  while (runner.stage < study.stages_size()) {
    const proto::Stage& stage = study.stages(runner.stage);
    const int64_t stage_end = runner.stage_start_step + stage_steps[runner.stage];
    bool stage_done = system.step_count() >= stage_end;
    // Both stops wait for the stage's minimum duration: a stage that starts at rest (a poured
    // column before release) would otherwise stop at its first sample.
    const auto past_minimum = [&](int64_t step) {
      return (step - runner.stage_start_step) * dt >= stage.minimum_duration_s() - 0.5 * dt;
    };
    std::string end_reason = "duration";
    while (!stage_done) {
      const int64_t next = system.step_count() + 1;
      const bool checkpoint_due = checkpoint_every > 0 && next >= checkpoint_due_step;
      const bool force_rebuild = checkpoint_due && next >= checkpoint_due_step + checkpoint_every;
      const int64_t rebuilds_before = system.rebuild_count();
      const absl::Status step_status = system.Step(force_rebuild);
      const bool checkpoint_now = checkpoint_due && system.rebuild_count() > rebuilds_before;
      if (!step_status.ok()) {
        return absl::Status(step_status.code(),
                            absl::StrCat("stage '", stage.name(), "': ", step_status.message(),
                                         write_checkpoints && checkpoint_every > 0
                                             ? absl::StrCat("; last good checkpoint kept at ",
                                                            options.checkpoint_path)
                                             : ""));
      }
      const int64_t step = system.step_count();
      const bool sample_now = step % sample_every == 0;
      if (sample_now) {
        record.time_series.times.push_back(system.time());
        record.time_series.samples.push_back(Sample(system));
        const double threshold = stage.stop_below_kinetic_energy_per_particle_j();
        if (threshold > 0.0 && past_minimum(step) &&
            record.time_series.samples.back()[0] / free_count < threshold) {
          stage_done = true;
          end_reason = "kinetic_energy";
        }
      }
      // Checked at every sample and on the very step the minimum is reached, so a run already
      // steady then ends its stage exactly where a fixed stage of the minimum's length would.
      if (!stage_done && stage.has_until_steady() && past_minimum(step) &&
          (sample_now || !past_minimum(step - 1))) {
        const std::optional<WindowChange> change =
            SteadyChange(study, stage.until_steady(), record.time_series);
        if (change.has_value() &&
            IsSteady(*change, stage.until_steady().max_tilt_change_deg(),
                     stage.until_steady().max_kinetic_energy_relative_change())) {
          stage_done = true;
          end_reason = "steady";
          if (progress) {
            std::fprintf(stderr,
                         "%s[%s] steady at t = %.4f s: over the last %.4g s the tilt changed by "
                         "%.3f deg and the kinetic energy by %.1f %%\n",
                         terminal ? "\n" : "", stage.name().c_str(), system.time(),
                         stage.until_steady().window_s(), change->tilt_change_deg,
                         100.0 * change->kinetic_energy_relative_change);
          }
        }
      }
      if (step >= stage_end) stage_done = true;
      // A stage that stopped early takes its unrun steps out of the ETA's total.
      if (stage_done && step < stage_end) eta_total_steps -= stage_end - step;
      const bool frames_on =
          frames_stage < 0 || runner.stage >= frames_stage ||
          (stage_done && runner.stage + 1 == frames_stage);
      // Half a step of slack so a start time on a frame step is kept despite rounding.
      if (frame_every > 0 && step % frame_every == 0 && frames_on &&
          system.time() >= study.output().frames_start_time_s() - 0.5 * dt) {
        RETURN_IF_ERROR(record.frames.Append(system.MakeSnapshot(with_contacts)));
      }
      if (stage_done) record.stage_end_reasons.back() = end_reason;
      if (stage_done && runner.stage + 1 < study.stages_size()) {
        runner.stage_start_step = step;
        start_stage(runner.stage + 1);
        record.stage_start_times_s.push_back(system.time());
        record.stage_end_reasons.emplace_back();
      }
      if (stage_done) ++runner.stage;
      if (checkpoint_now) {
        checkpoint_due_step = FirstMultipleAfter(step, checkpoint_every);
        if (write_checkpoints) RETURN_IF_ERROR(write_checkpoint());
      }
      if (progress) {
        const Clock::time_point now = Clock::now();
        const double since = std::chrono::duration<double>(now - last_report).count();
        if (since >= progress_interval) {
          last_report = now;
          const double elapsed = std::chrono::duration<double>(now - started).count();
          const double rate = recent_rate.Add(elapsed, step);
          const double eta = (eta_total_steps - step) / std::max(rate, 1e-9);
          // Until the last stage that may stop early has stopped, the total is an upper bound.
          bool may_stop_early = false;
          for (int k = runner.stage; k < study.stages_size(); ++k) {
            may_stop_early = may_stop_early || study.stages(k).has_until_steady() ||
                             study.stages(k).stop_below_kinetic_energy_per_particle_j() > 0.0;
          }
          std::fprintf(stderr,
                       "%s[%s] t = %.4f s  step %lld/%s%lld  %.3g steps/s  %.3g particle-steps/s  "
                       "ETA %s%s   %s",
                       terminal ? "\r" : "", stage.name().c_str(), system.time(),
                       static_cast<long long>(step), may_stop_early ? "≤" : "",
                       static_cast<long long>(eta_total_steps), rate,
                       rate * system.particles().size(), may_stop_early ? "≤ " : "",
                       FormatDuration(std::max(0.0, eta)).c_str(), terminal ? "" : "\n");
          std::fflush(stderr);
        }
      }
      if (options.abort_after_step >= 0 && step >= options.abort_after_step) {
        record.aborted = true;
        return record;
      }
    }
  }
  if (record.frames.empty() || record.frames.stamps().back().step != system.step_count()) {
    RETURN_IF_ERROR(record.frames.Append(system.MakeSnapshot(with_contacts)));
  }
  record.steps = system.step_count();
  record.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  record.particle_steps = (record.steps - first_step) * system.particles().size();
  if (!options.quiet) {
    if (terminal) std::fprintf(stderr, "\n");
    // A resumed run's wall time and particle-steps cover only this piece; name its first step so
    // the line is not read as the whole run's cost.
    const std::string resumed =
        first_step > 0 ? absl::StrFormat(" (resumed at step %lld: %lld steps in this piece)",
                                         static_cast<long long>(first_step),
                                         static_cast<long long>(record.steps - first_step))
                       : std::string();
    std::fprintf(stderr,
                 "%s: %lld steps%s (t = %.4f s) of %d particles in %.1f s: %.3g particle-steps/s, "
                 "%lld neighbour-list builds\n",
                 study.name().c_str(), static_cast<long long>(record.steps), resumed.c_str(),
                 system.time(), system.particles().size(), record.wall_seconds,
                 record.particle_steps / std::max(record.wall_seconds, 1e-9),
                 static_cast<long long>(system.rebuild_count()));
  }
  return record;
}

}  // namespace granular
