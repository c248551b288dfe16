#include "granular/sim/study_runner.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/protobuf/text_format.h"
#include "granular/common/status_macros.h"
#include "granular/sim/checkpoint.h"

namespace granular {
namespace {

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

std::string Fingerprint(const proto::Study& study) {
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

}  // namespace

absl::StatusOr<RunRecord> RunStudy(const proto::Study& study, const RunOptions& options) {
  ASSIGN_OR_RETURN(BuiltSystem built, BuildSystem(study, options.base_dir, options.threads));
  DemSystem& system = *built.system;
  const double dt = built.info.time_step;

  std::vector<int64_t> stage_steps;
  for (const proto::Stage& stage : study.stages()) {
    stage_steps.push_back(std::max<int64_t>(1, std::llround(stage.duration_s() / dt)));
  }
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
  // Neighbour lists are rebuilt at every checkpoint step whether or not a checkpoint file is
  // written, so the output never depends on --checkpoint being given.
  const int64_t checkpoint_every = study.output().checkpoint_interval_steps();
  const bool write_checkpoints = !options.checkpoint_path.empty();
  const bool with_contacts = study.output().write_contacts();

  RunRecord record;
  record.info = built.info;
  record.time_series.names = {"kinetic_energy_j", "potential_energy_j", "elastic_energy_j",
                              "center_of_mass_x_m", "center_of_mass_y_m", "center_of_mass_z_m",
                              "contact_count", "max_speed_m_per_s"};
  RunnerState runner;
  const std::string fingerprint = Fingerprint(study);

  auto start_stage = [&](int32_t stage) {
    for (const std::string& name : study.stages(stage).remove_walls()) {
      for (int w = 0; w < static_cast<int>(system.walls().size()); ++w) {
        if (system.walls()[w].name == name) system.RemoveWall(w);
      }
    }
  };

  if (options.restart) {
    ASSIGN_OR_RETURN(std::vector<char> payload,
                     ReadCheckpointFile(options.checkpoint_path, fingerprint));
    ByteReader in(payload);
    SystemState state;
    uint64_t frame_count = 0;
    bool ok = GetSystemState(in, state) && in.Get(runner.stage) &&
              in.Get(runner.stage_start_step) && in.Get(frame_count);
    for (uint64_t f = 0; ok && f < frame_count; ++f) {
      record.frames.emplace_back();
      ok = GetSnapshot(in, record.frames.back());
    }
    uint64_t sample_count = 0;
    ok = ok && in.GetVector(record.time_series.times) && in.Get(sample_count);
    for (uint64_t k = 0; ok && k < sample_count; ++k) {
      record.time_series.samples.emplace_back();
      ok = in.GetVector(record.time_series.samples.back());
    }
    if (!ok || !in.at_end()) {
      return absl::DataLossError(
          absl::StrCat("checkpoint '", options.checkpoint_path, "' is corrupt"));
    }
    system.Restore(state);
  } else {
    system.Initialize();
    start_stage(0);
    record.time_series.times.push_back(system.time());
    record.time_series.samples.push_back(Sample(system));
  }

  auto write_checkpoint = [&]() -> absl::Status {
    ByteWriter out;
    PutSystemState(system.Save(), out);
    out.Put(runner.stage);
    out.Put(runner.stage_start_step);
    out.Put<uint64_t>(record.frames.size());
    for (const Snapshot& frame : record.frames) PutSnapshot(frame, out);
    out.PutVector(record.time_series.times);
    out.Put<uint64_t>(record.time_series.samples.size());
    for (const auto& sample : record.time_series.samples) out.PutVector(sample);
    return WriteCheckpointFile(options.checkpoint_path, fingerprint, out.bytes());
  };

  const bool terminal = !options.quiet && isatty(STDERR_FILENO);
  const bool progress = !options.quiet;
  const double progress_interval = terminal ? kProgressIntervalSeconds : kLogProgressIntervalSeconds;
  const Clock::time_point started = Clock::now();
  Clock::time_point last_report = started;
  const int64_t first_step = system.step_count();
  const int32_t free_count = system.free_particle_count();

  while (runner.stage < study.stages_size()) {
    const proto::Stage& stage = study.stages(runner.stage);
    const int64_t stage_end = runner.stage_start_step + stage_steps[runner.stage];
    bool stage_done = system.step_count() >= stage_end;
    while (!stage_done) {
      const int64_t next = system.step_count() + 1;
      const bool checkpoint_now = checkpoint_every > 0 && next % checkpoint_every == 0;
      const absl::Status step_status = system.Step(/*force_rebuild=*/checkpoint_now);
      if (!step_status.ok()) {
        return absl::Status(step_status.code(),
                            absl::StrCat("stage '", stage.name(), "': ", step_status.message(),
                                         write_checkpoints && checkpoint_every > 0
                                             ? absl::StrCat("; last good checkpoint kept at ",
                                                            options.checkpoint_path)
                                             : ""));
      }
      const int64_t step = system.step_count();
      if (step % sample_every == 0) {
        record.time_series.times.push_back(system.time());
        record.time_series.samples.push_back(Sample(system));
        const double threshold = stage.stop_below_kinetic_energy_per_particle_j();
        // A stage that starts at rest (a poured column before release) would otherwise stop at
        // its first sample; the criterion only applies after the stage's minimum duration.
        const bool past_minimum =
            (step - runner.stage_start_step) * dt >= stage.minimum_duration_s() - 0.5 * dt;
        if (threshold > 0.0 && past_minimum &&
            record.time_series.samples.back()[0] / free_count < threshold) {
          stage_done = true;
        }
      }
      // Half a step of slack so a start time on a frame step is kept despite rounding.
      if (frame_every > 0 && step % frame_every == 0 &&
          system.time() >= study.output().frames_start_time_s() - 0.5 * dt) {
        record.frames.push_back(system.MakeSnapshot(with_contacts));
      }
      if (step >= stage_end) stage_done = true;
      if (stage_done && runner.stage + 1 < study.stages_size()) {
        runner.stage_start_step = step;
        start_stage(runner.stage + 1);
      }
      if (stage_done) ++runner.stage;
      if (checkpoint_now && write_checkpoints) RETURN_IF_ERROR(write_checkpoint());
      if (progress) {
        const Clock::time_point now = Clock::now();
        const double since = std::chrono::duration<double>(now - last_report).count();
        if (since >= progress_interval) {
          last_report = now;
          const double elapsed = std::chrono::duration<double>(now - started).count();
          const double rate = (step - first_step) / elapsed;
          const double eta = (planned_steps - step) / std::max(rate, 1e-9);
          std::fprintf(stderr,
                       "%s[%s] t = %.4f s  step %lld/%lld  %.3g steps/s  %.3g particle-steps/s  "
                       "ETA %s   %s",
                       terminal ? "\r" : "", stage.name().c_str(), system.time(), static_cast<long long>(step),
                       static_cast<long long>(planned_steps), rate, rate * system.particles().size(),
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
  if (record.frames.empty() || record.frames.back().step != system.step_count()) {
    record.frames.push_back(system.MakeSnapshot(with_contacts));
  }
  record.steps = system.step_count();
  record.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  record.particle_steps = (record.steps - first_step) * system.particles().size();
  if (!options.quiet) {
    if (terminal) std::fprintf(stderr, "\n");
    std::fprintf(stderr,
                 "%s: %lld steps (t = %.4f s) of %d particles in %.1f s: %.3g particle-steps/s, "
                 "%lld neighbour-list builds\n",
                 study.name().c_str(), static_cast<long long>(record.steps), system.time(),
                 system.particles().size(), record.wall_seconds,
                 record.particle_steps / std::max(record.wall_seconds, 1e-9),
                 static_cast<long long>(system.rebuild_count()));
  }
  return record;
}

}  // namespace granular
