// effect_library.cc -- the candidate effects of studies/sim2real/README.md, registered with
// SIM2REAL_REGISTER_EFFECT. Priors are the ranges in which an effect counts as present: an
// effect whose value sits inside the baseline's noise is not one the measurements can name.
#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "studies/sim2real/effects.h"

namespace granular::sim2real {
namespace {

using Values = std::vector<double>;

absl::Status NeedFreeMaterial(const proto::Study& study) {
  if (FreeParticleMaterials(study).empty())
    return absl::FailedPreconditionError("no free particle source");
  return absl::OkStatus();
}

absl::Status Always(const proto::Study& study) { return NeedFreeMaterial(study); }

// True if the plane wall passes within one max diameter of a lattice source's box: the grains
// start against it (a far end stop that only catches rebounders is not a side wall).
bool TouchesColumn(const proto::Study& study, const proto::Wall& wall) {
  if (!wall.has_plane()) return true;
  const auto& n = wall.plane().normal();
  const auto& q = wall.plane().point_m();
  for (const proto::ParticleSource& p : study.particles()) {
    if (!p.has_lattice()) continue;
    const auto& lo = p.lattice().box_min_m();
    const auto& hi = p.lattice().box_max_m();
    // Signed distance range of the box corners from the plane.
    double dmin = 1e300, dmax = -1e300;
    for (int c = 0; c < 8; ++c) {
      const double x = (c & 1) ? hi.x() : lo.x(), y = (c & 2) ? hi.y() : lo.y(),
                   z = (c & 4) ? hi.z() : lo.z();
      const double d = (x - q.x()) * n.x() + (y - q.y()) * n.y() + (z - q.z()) * n.z();
      dmin = std::min(dmin, d), dmax = std::max(dmax, d);
    }
    const double reach = p.sizes().max_diameter_m() * std::sqrt(n.x() * n.x() + n.y() * n.y() + n.z() * n.z());
    if (dmin <= reach && dmax >= -reach) return true;
  }
  return false;
}

// Walls that stand through the whole run with a horizontal normal against the column: side
// walls and back walls.
std::vector<const proto::Wall*> StandingSideWalls(const proto::Study& study) {
  std::vector<const proto::Wall*> out;
  for (const proto::Wall& wall : study.walls()) {
    if (!TouchesColumn(study, wall)) continue;
    bool removed = wall.remove_at_time_s() > 0.0;
    for (const proto::Stage& stage : study.stages())
      for (const std::string& name : stage.remove_walls()) removed |= name == wall.name();
    if (removed) continue;
    double nz = 1.0;
    if (wall.has_plane()) nz = wall.plane().normal().z();
    if (wall.has_plate()) nz = wall.plate().normal().z();
    if (wall.has_plane() || wall.has_plate()) {
      if (std::abs(nz) < 0.1) out.push_back(&wall);
    }
  }
  return out;
}

// Upward-facing plane walls (the floor) and the materials glued on any wall.
std::vector<std::string> BaseMaterials(const proto::Study& study) {
  std::vector<std::string> out = GluedParticleMaterials(study);
  for (const proto::Wall& wall : study.walls())
    if (wall.has_plane() && wall.plane().normal().z() > 0.9) out.push_back(wall.material());
  return out;
}

void SetSliding(proto::Study* study, const std::vector<std::string>& first,
                const std::vector<std::string>& second, double mu) {
  for (const std::string& a : first)
    for (const std::string& b : second) {
      MutableMaterialPairCoefficients(study, a, b)->set_sliding_friction(mu);
    }
}

EffectDefinition RollingResistance() {
  EffectDefinition e;
  e.name = "rolling_resistance";
  e.description =
      "inter-particle rolling friction mu_r (epsd2), the thesis's stand-in for non-sphericity "
      "(App. C.1)";
  e.parameters = {{"mu_r", "1", 0.02, 0.15,
                   {"contact.rolling.model", "contact.default_pair.rolling_friction",
                    "contact.pairs[particle,particle|glued|rolling wall].rolling_friction"}}};
  e.baseline = [](const proto::Study& s) -> absl::StatusOr<Values> {
    const std::string m = FreeParticleMaterials(s).front();
    if (s.contact().rolling().model() == proto::RollingResistance::NONE) return Values{0.0};
    return Values{MaterialPairCoefficients(s, m, m).rolling_friction()};
  };
  e.applicable = Always;
  e.apply = [](const Values& v, proto::Study* s) {
    if (s->contact().rolling().model() == proto::RollingResistance::NONE)
      s->mutable_contact()->mutable_rolling()->set_model(proto::RollingResistance::EPSD2);
    const std::vector<std::string> free = FreeParticleMaterials(*s);
    std::vector<std::string> others = free;
    for (const std::string& g : GluedParticleMaterials(*s)) others.push_back(g);
    for (const proto::Wall& w : s->walls())
      if (w.rolling_friction()) others.push_back(w.material());
    s->mutable_contact()->mutable_default_pair()->set_rolling_friction(v[0]);
    for (const std::string& a : free)
      for (const std::string& b : others) {
        MutableMaterialPairCoefficients(s, a, b)->set_rolling_friction(v[0]);
      }
    return absl::OkStatus();
  };
  return e;
}

EffectDefinition ParticleShape() {
  EffectDefinition e;
  e.name = "particle_shape";
  e.description =
      "particle-shape imperfection (elongated/faceted grains as level sets); needs LS-DEM "
      "coupled to the collapse studies";
  e.parameters = {{"aspect_ratio", "1", 1.0, 1.5, {"particles[*].shape"}}};
  e.available = false;
  e.unavailable_reason = "LS-DEM shapes are not yet coupled to the DEM study runner";
  return e;
}

EffectDefinition SideWallFriction() {
  EffectDefinition e;
  e.name = "side_wall_friction";
  e.description = "sliding friction between grains and the standing (vertical) walls";
  e.parameters = {{"mu_w", "1", 0.25, 0.8, {"contact.pairs[particle,side wall].sliding_friction"}}};
  e.baseline = [](const proto::Study& s) -> absl::StatusOr<Values> {
    const auto walls = StandingSideWalls(s);
    if (walls.empty()) return absl::FailedPreconditionError("no standing side walls");
    return Values{MaterialPairCoefficients(s, FreeParticleMaterials(s).front(),
                                           walls.front()->material())
                      .sliding_friction()};
  };
  e.applicable = [](const proto::Study& s) {
    if (StandingSideWalls(s).empty())
      return absl::FailedPreconditionError("the study has no standing side walls");
    return NeedFreeMaterial(s);
  };
  e.apply = [](const Values& v, proto::Study* s) {
    std::vector<std::string> walls;
    for (const proto::Wall* w : StandingSideWalls(*s)) walls.push_back(w->material());
    SetSliding(s, FreeParticleMaterials(*s), walls, v[0]);
    return absl::OkStatus();
  };
  return e;
}

EffectDefinition BaseFrictionAndDamping() {
  EffectDefinition e;
  e.name = "base_friction_and_damping";
  e.description =
      "grain-base sliding friction mu_b (glued beads and floor) together with a global viscous "
      "damping xi (air drag, thesis eq. 2.13-2.14)";
  e.parameters = {
      {"mu_b", "1", 0.05, 0.8, {"contact.pairs[particle,glued|floor].sliding_friction"}},
      {"xi", "1/s", 2.0, 30.0, {"integrator.scheme", "integrator.global_damping_per_s"}}};
  e.baseline = [](const proto::Study& s) -> absl::StatusOr<Values> {
    const auto base = BaseMaterials(s);
    if (base.empty()) return absl::FailedPreconditionError("no floor or glued layer");
    return Values{MaterialPairCoefficients(s, FreeParticleMaterials(s).front(), base.front())
                      .sliding_friction(),
                  s.integrator().global_damping_per_s()};
  };
  e.applicable = [](const proto::Study& s) {
    if (BaseMaterials(s).empty())
      return absl::FailedPreconditionError("the study has no floor or glued layer");
    return NeedFreeMaterial(s);
  };
  e.apply = [](const Values& v, proto::Study* s) {
    SetSliding(s, FreeParticleMaterials(*s), BaseMaterials(*s), v[0]);
    proto::Integrator* integrator = s->mutable_integrator();
    // xi = 0 keeps the baseline's velocity Verlet; the damped scheme is eq. 2.13-2.14.
    integrator->set_scheme(v[1] > 0.0 ? proto::Integrator::CENTERED_DAMPED
                                      : proto::Integrator::VELOCITY_VERLET);
    integrator->set_global_damping_per_s(std::max(0.0, v[1]));
    return absl::OkStatus();
  };
  return e;
}

EffectDefinition Polydispersity() {
  EffectDefinition e;
  e.name = "polydispersity";
  e.description =
      "width of the free grains' size distribution: sd = w d̄, truncated to d̄ (1 ± 2w), mean "
      "kept";
  e.parameters = {{"w", "1", 0.08, 0.15,
                   {"particles[free].sizes.standard_deviation_m",
                    "particles[free].sizes.min_diameter_m", "particles[free].sizes.max_diameter_m"}}};
  e.baseline = [](const proto::Study& s) -> absl::StatusOr<Values> {
    for (const proto::ParticleSource& p : s.particles())
      if (p.has_lattice())
        return Values{p.sizes().standard_deviation_m() / p.sizes().mean_diameter_m()};
    return absl::FailedPreconditionError("no lattice particle source");
  };
  e.applicable = [](const proto::Study& s) {
    for (const proto::ParticleSource& p : s.particles())
      if (p.has_lattice()) return absl::OkStatus();
    return absl::FailedPreconditionError("no lattice particle source to widen");
  };
  e.apply = [](const Values& v, proto::Study* s) {
    for (proto::ParticleSource& p : *s->mutable_particles()) {
      if (!p.has_lattice()) continue;
      proto::SizeDistribution* sizes = p.mutable_sizes();
      const double mean = sizes->mean_diameter_m();
      const double w = std::max(0.0, v[0]);
      sizes->set_standard_deviation_m(w * mean);
      sizes->set_min_diameter_m(std::min(sizes->min_diameter_m(), mean * (1.0 - 2.0 * w)));
      sizes->set_max_diameter_m(std::max(sizes->max_diameter_m(), mean * (1.0 + 2.0 * w)));
    }
    return absl::OkStatus();
  };
  return e;
}

EffectDefinition ContactStiffness() {
  EffectDefinition e;
  e.name = "contact_stiffness";
  e.description = "normal contact stiffness k_n (softer contacts: longer collisions, more overlap)";
  e.parameters = {{"k_n", "mean weight per diameter", 5e3, 1e4,
                   {"contact.hooke.normal_stiffness_in_mean_weight_per_diameter"}}};
  e.baseline = [](const proto::Study& s) -> absl::StatusOr<Values> {
    if (!s.contact().has_hooke() ||
        s.contact().hooke().normal_stiffness_case() !=
            proto::HookeContact::kNormalStiffnessInMeanWeightPerDiameter)
      return absl::FailedPreconditionError("needs hooke.normal_stiffness_in_mean_weight_per_diameter");
    return Values{s.contact().hooke().normal_stiffness_in_mean_weight_per_diameter()};
  };
  e.applicable = [](const proto::Study& s) {
    if (!s.contact().has_hooke() ||
        s.contact().hooke().normal_stiffness_case() !=
            proto::HookeContact::kNormalStiffnessInMeanWeightPerDiameter)
      return absl::FailedPreconditionError(
          "the contact law is not Hookean with stiffness in mean weight per diameter");
    return absl::OkStatus();
  };
  e.apply = [](const Values& v, proto::Study* s) {
    s->mutable_contact()->mutable_hooke()->set_normal_stiffness_in_mean_weight_per_diameter(v[0]);
    return absl::OkStatus();
  };
  return e;
}

EffectDefinition Restitution() {
  EffectDefinition e;
  e.name = "restitution";
  e.description = "normal coefficient of restitution e of every pair";
  e.parameters = {{"e", "1", 0.3, 0.95,
                   {"contact.default_pair.restitution", "contact.pairs[*].restitution"}}};
  e.baseline = [](const proto::Study& s) -> absl::StatusOr<Values> {
    const std::string m = FreeParticleMaterials(s).front();
    return Values{MaterialPairCoefficients(s, m, m).restitution()};
  };
  e.applicable = [](const proto::Study& s) {
    if (!s.contact().has_hooke() || !s.contact().hooke().damping_from_restitution())
      return absl::FailedPreconditionError("damping is not restitution-based");
    return NeedFreeMaterial(s);
  };
  e.apply = [](const Values& v, proto::Study* s) {
    const double e = std::clamp(v[0], 1e-3, 1.0);
    s->mutable_contact()->mutable_default_pair()->set_restitution(e);
    for (proto::MaterialPair& pair : *s->mutable_contact()->mutable_pairs())
      pair.mutable_coefficients()->set_restitution(e);
    return absl::OkStatus();
  };
  return e;
}

EffectDefinition ParticleFriction() {
  EffectDefinition e;
  e.name = "particle_friction";
  e.description =
      "re-calibrated inter-particle sliding friction mu_p (the baseline's own parameter; the "
      "thesis sweeps it 0.1-0.8 in Fig. C.1(b))";
  // Searched over the thesis's sweep [0.1, 0.8] (the App. C.1 argument needs the whole of it:
  // "mu_p saturates"); present only in [0.1, 0.3], at least 0.1 below the baseline's 0.4: above
  // it the piles' final shape saturates (thesis Fig. C.1(b); README, "Effects") and a
  // re-calibration there changes nothing the measurements can see.
  e.parameters = {{"mu_p", "1", 0.1, 0.8,
                   {"contact.default_pair.sliding_friction",
                    "contact.pairs[particle,particle].sliding_friction"},
                   0.1, 0.3}};
  e.baseline = [](const proto::Study& s) -> absl::StatusOr<Values> {
    const std::string m = FreeParticleMaterials(s).front();
    return Values{MaterialPairCoefficients(s, m, m).sliding_friction()};
  };
  e.applicable = Always;
  e.apply = [](const Values& v, proto::Study* s) {
    const std::vector<std::string> free = FreeParticleMaterials(*s);
    const std::string m = free.front();
    if (MaterialPairCoefficients(*s, m, m).sliding_friction() ==
        s->contact().default_pair().sliding_friction()) {
      // Pairs that inherit default_pair keep inheriting the old value: pin them first.
      for (const proto::Material& other : s->materials()) {
        (void)MutableMaterialPairCoefficients(s, m, other.name());
      }
    }
    s->mutable_contact()->mutable_default_pair()->set_sliding_friction(v[0]);
    SetSliding(s, free, free, v[0]);
    return absl::OkStatus();
  };
  return e;
}

SIM2REAL_REGISTER_EFFECT(RollingResistance());
SIM2REAL_REGISTER_EFFECT(ParticleShape());
SIM2REAL_REGISTER_EFFECT(SideWallFriction());
SIM2REAL_REGISTER_EFFECT(BaseFrictionAndDamping());
SIM2REAL_REGISTER_EFFECT(Polydispersity());
SIM2REAL_REGISTER_EFFECT(ContactStiffness());
SIM2REAL_REGISTER_EFFECT(Restitution());
SIM2REAL_REGISTER_EFFECT(ParticleFriction());

}  // namespace
}  // namespace granular::sim2real
