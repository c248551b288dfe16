#include "studies/sim2real/extractors.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "granular/common/status_macros.h"
#include "studies/appC_calibration/column_collapse_observables.h"
#include "studies/sim2real/drum_front_observables.h"
#include "studies/sim2real/slab_profile_observables.h"

namespace granular::sim2real {
namespace {

std::map<std::string, Extractor>& Registry() {
  static auto* registry = new std::map<std::string, Extractor>;
  return *registry;
}

double Parameter(const proto::Study& study, const std::string& key, double fallback) {
  const auto it = study.analysis_parameters().find(key);
  return it == study.analysis_parameters().end() ? fallback : it->second;
}

absl::StatusOr<std::vector<double>> SlabExtract(const proto::Study& study, const RunRecord& record,
                                                const std::vector<ObservableRequest>& requests) {
  SlabProfileOptions options;
  options.floor_z = Parameter(study, "floor_z_m", 0.0);
  options.origin_x = Parameter(study, "origin_x_m", 0.0);
  options.two_sided = Parameter(study, "two_sided", 0.0) != 0.0;
  options.mean_diameter = record.info.mean_diameter;
  ASSIGN_OR_RETURN(const Snapshot final, record.frames.ReadLast());
  auto scalars = SlabScalarObservables(final, options);
  if (!scalars.ok()) return scalars.status();
  std::vector<double> out;
  for (const ObservableRequest& r : requests) {
    if (r.observable == "profile_height_m") {
      if (!r.has_coordinate)
        return absl::InvalidArgumentError("profile_height_m needs a coordinate (s [m])");
      auto h = SlabProfileHeights(final, options, {r.coordinate});
      if (!h.ok()) return h.status();
      out.push_back(h->front());
      continue;
    }
    const auto it = scalars->find(r.observable);
    if (it == scalars->end() || r.has_coordinate) {
      return absl::InvalidArgumentError(absl::StrCat(
          "slab_profile extractor: unknown observable '", r.observable,
          r.has_coordinate ? "' with a coordinate" : "'",
          "; known: profile_height_m (with coordinate s [m]), angle_of_repose_deg, "
          "pile_height_m, runout_m, center_of_mass_height_m, center_of_mass_distance_m"));
    }
    out.push_back(it->second);
  }
  return out;
}

absl::StatusOr<std::vector<double>> DrumExtract(const proto::Study& study, const RunRecord& record,
                                                const std::vector<ObservableRequest>& requests) {
  auto drum = AnalyseDrumFront(study, record);
  if (!drum.ok()) return drum.status();
  std::vector<double> out;
  for (const ObservableRequest& r : requests) {
    if (r.observable == "front_velocity_m_per_s") {
      if (!r.has_coordinate) {
        return absl::InvalidArgumentError(
            "front_velocity_m_per_s needs a coordinate (depth z below the drum axis [m])");
      }
      auto v = FrontVelocityAt(drum->bands, r.coordinate);
      if (!v.ok()) return v.status();
      out.push_back(*v);
      continue;
    }
    const auto it = drum->scalars.find(r.observable);
    if (it == drum->scalars.end() || r.has_coordinate) {
      std::vector<std::string> names;
      for (const auto& [name, value] : drum->scalars) names.push_back(name);
      return absl::InvalidArgumentError(absl::StrCat(
          "drum_front extractor: unknown observable '", r.observable,
          r.has_coordinate ? "' with a coordinate" : "'",
          "; known: front_velocity_m_per_s (with coordinate z [m]), ", absl::StrJoin(names, ", ")));
    }
    out.push_back(it->second);
  }
  return out;
}

bool RegisterBuiltIns() {
  Registry()["slab_profile"] = SlabExtract;
  // The appendix-C study's own extractor, unchanged (plate at z = 0 in every config).
  Registry()["column_collapse"] = ScalarExtractor(
      [](const proto::Study&,
         const RunRecord& record) -> absl::StatusOr<std::map<std::string, double>> {
        ASSIGN_OR_RETURN(const Snapshot final, record.frames.ReadLast());
        return ColumnCollapseObservables(final, 0.0, record.info.mean_diameter);
      });
  // The drum calibration's front-glass camera (App. C.2): θ_d and the v_yw(z) profile.
  Registry()["drum_front"] = DrumExtract;
  return true;
}

void EnsureBuiltIns() { static const bool done = RegisterBuiltIns(); (void)done; }

}  // namespace

void RegisterExtractor(const std::string& name, Extractor extractor) {
  EnsureBuiltIns();
  Registry()[name] = std::move(extractor);
}

absl::StatusOr<Extractor> FindExtractor(const std::string& name) {
  EnsureBuiltIns();
  const auto it = Registry().find(name);
  if (it == Registry().end()) {
    std::vector<std::string> names;
    for (const auto& [n, e] : Registry()) names.push_back(n);
    return absl::NotFoundError(absl::StrCat("unknown extractor '", name, "'; registered: ",
                                            absl::StrJoin(names, ", ")));
  }
  return it->second;
}

Extractor ScalarExtractor(
    std::function<absl::StatusOr<std::map<std::string, double>>(const proto::Study&,
                                                                const RunRecord&)> scalars) {
  return [scalars](const proto::Study& study, const RunRecord& record,
                   const std::vector<ObservableRequest>& requests)
             -> absl::StatusOr<std::vector<double>> {
    auto values = scalars(study, record);
    if (!values.ok()) return values.status();
    std::vector<double> out;
    for (const ObservableRequest& r : requests) {
      const auto it = values->find(r.observable);
      if (it == values->end() || r.has_coordinate) {
        std::vector<std::string> names;
        for (const auto& [n, v] : *values) names.push_back(n);
        return absl::InvalidArgumentError(absl::StrCat("unknown scalar observable '", r.observable,
                                                       "'; known: ", absl::StrJoin(names, ", ")));
      }
      out.push_back(it->second);
    }
    return out;
  };
}

}  // namespace granular::sim2real
