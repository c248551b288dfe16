#include "studies/sim2real/effects.h"

#include "gtest/gtest.h"
#include "granular/sim/study_config.h"

namespace granular::sim2real {
namespace {

proto::Study Slab() {
  auto study = LoadStudy("studies/sim2real/configs/slab_collapse.pbtxt");
  EXPECT_TRUE(study.ok()) << study.status();
  return *study;
}

TEST(EffectLibrary, DeclaresTheIssueCandidates) {
  for (const char* name : {"rolling_resistance", "particle_shape", "side_wall_friction",
                           "base_friction_and_damping", "polydispersity", "contact_stiffness",
                           "restitution", "particle_friction"}) {
    EXPECT_NE(EffectRegistry::Global().Find(name), nullptr) << name;
  }
  EXPECT_FALSE(EffectRegistry::Global().Find("particle_shape")->available);
}

// Every available effect: its baseline reads back what the config holds, and applying a prior
// value and reading the baseline of the edited study returns that value (the edit lands in the
// fields the effect declares), and the edited study stays valid.
TEST(EffectLibrary, ApplyRoundTripsThroughBaseline) {
  const proto::Study slab = Slab();
  for (const EffectDefinition* e : EffectRegistry::Global().All()) {
    if (!e->available) continue;
    ASSERT_TRUE(e->applicable(slab).ok()) << e->name;
    std::vector<double> values;
    for (const EffectParameter& p : e->parameters) values.push_back(0.3 * p.prior_min + 0.7 * p.prior_max);
    proto::Study edited = slab;
    ASSERT_TRUE(e->apply(values, &edited).ok()) << e->name;
    EXPECT_TRUE(ValidateStudy(edited).ok()) << e->name;
    auto back = e->baseline(edited);
    ASSERT_TRUE(back.ok()) << e->name;
    for (size_t j = 0; j < values.size(); ++j) EXPECT_NEAR((*back)[j], values[j], 1e-12) << e->name;
  }
}

TEST(EffectLibrary, SideWallFrictionNeedsStandingWalls) {
  auto heap = LoadStudy("studies/sim2real/configs/heap.pbtxt");
  ASSERT_TRUE(heap.ok());
  EXPECT_FALSE(EffectRegistry::Global().Find("side_wall_friction")->applicable(*heap).ok());
}

// The drum's end walls (rear plane and front glass, §3.4's side walls) are the side walls; the
// mantle (a cylinder) is not, and its glued beads are the base.
TEST(EffectLibrary, DrumSideWallsAreTheEndWalls) {
  auto drum = LoadStudy("studies/sim2real/configs/drum_fast.pbtxt");
  ASSERT_TRUE(drum.ok()) << drum.status();
  const EffectDefinition* e = EffectRegistry::Global().Find("side_wall_friction");
  ASSERT_TRUE(e->applicable(*drum).ok());
  proto::Study edited = *drum;
  ASSERT_TRUE(e->apply({0.6}, &edited).ok());
  EXPECT_DOUBLE_EQ(MaterialPairCoefficients(edited, "glass", "side_glass").sliding_friction(), 0.6);
  EXPECT_DOUBLE_EQ(MaterialPairCoefficients(edited, "glass", "wall_glass").sliding_friction(), 0.4);
  const EffectDefinition* base = EffectRegistry::Global().Find("base_friction_and_damping");
  ASSERT_TRUE(base->apply({0.2, 5.0}, &edited).ok());
  EXPECT_DOUBLE_EQ(MaterialPairCoefficients(edited, "glass", "wall_glass").sliding_friction(), 0.2);
  EXPECT_DOUBLE_EQ(MaterialPairCoefficients(edited, "glass", "side_glass").sliding_friction(), 0.6);
}

// The slab keeps its side walls: both channel walls and the back wall, not the far end stop.
TEST(EffectLibrary, SlabSideWallsExcludeTheEndStop) {
  proto::Study slab = Slab();
  slab.mutable_walls(4)->set_material("end_glass");  // "end", the stop far beyond the pile
  auto* m = slab.add_materials();
  m->set_name("end_glass");
  m->set_density_kg_per_m3(2500);
  const EffectDefinition* e = EffectRegistry::Global().Find("side_wall_friction");
  ASSERT_EQ(slab.walls(4).name(), "end");
  ASSERT_TRUE(e->apply({0.6}, &slab).ok());
  EXPECT_DOUBLE_EQ(MaterialPairCoefficients(slab, "glass", "side_glass").sliding_friction(), 0.6);
  EXPECT_NE(MaterialPairCoefficients(slab, "glass", "end_glass").sliding_friction(), 0.6);
}

TEST(EffectLibrary, ParticleFrictionLeavesWallPairsAlone) {
  proto::Study slab = Slab();
  const EffectDefinition* e = EffectRegistry::Global().Find("particle_friction");
  ASSERT_TRUE(e->apply({0.7}, &slab).ok());
  EXPECT_DOUBLE_EQ(MaterialPairCoefficients(slab, "glass", "glass").sliding_friction(), 0.7);
  EXPECT_DOUBLE_EQ(MaterialPairCoefficients(slab, "glass", "side_glass").sliding_friction(), 0.1);
}

// A model's search range replaces the searched range of that parameter only, keeps the
// library's range as the present range, and leaves the registry's definition alone; bad ranges
// are refused by name.
TEST(EffectLibrary, ModelSearchRangesWidenOnlyTheNamedParameter) {
  const EffectDefinition* rolling = EffectRegistry::Global().Find("rolling_resistance");
  const EffectDefinition* restitution = EffectRegistry::Global().Find("restitution");
  ASSERT_NE(rolling, nullptr);
  ASSERT_NE(restitution, nullptr);
  const double library_min = rolling->parameters[0].prior_min;
  const double library_max = rolling->parameters[0].prior_max;
  proto::Sim2RealModel model;
  auto* range = model.add_search_ranges();
  range->set_effect("rolling_resistance");
  range->set_parameter("mu_r");
  range->set_min(0.02);
  range->set_max(0.3);
  std::vector<const EffectDefinition*> candidates = {restitution, rolling};
  std::deque<EffectDefinition> searched;
  ASSERT_TRUE(ApplySearchRanges(model, &candidates, &searched).ok());
  EXPECT_EQ(candidates[0], restitution);
  ASSERT_NE(candidates[1], rolling);
  const EffectParameter& mu_r = candidates[1]->parameters[0];
  EXPECT_EQ(mu_r.prior_min, 0.02);
  EXPECT_EQ(mu_r.prior_max, 0.3);
  EXPECT_EQ(mu_r.PresentMin(), library_min);
  EXPECT_EQ(mu_r.PresentMax(), library_max);
  EXPECT_EQ(rolling->parameters[0].prior_max, library_max);  // the registry is untouched

  range->set_max(0.01);  // below min
  candidates = {restitution, rolling};
  EXPECT_FALSE(ApplySearchRanges(model, &candidates, &searched).ok());
  range->set_max(0.3);
  range->set_parameter("mu_s");
  EXPECT_FALSE(ApplySearchRanges(model, &candidates, &searched).ok());
  range->set_parameter("mu_r");
  candidates = {restitution};  // not a candidate
  EXPECT_FALSE(ApplySearchRanges(model, &candidates, &searched).ok());
}

}  // namespace
}  // namespace granular::sim2real
