// Two square rings (shape_library.h, the chain-mail link of Fig. 4.3) linked like chain links
// hold together: pulled apart, the bars meet at the separation the geometry predicts and the
// contact force then rises with the pull as k_n times the bars' overlap; rings placed apart
// feel nothing.
//
// Ring A: side L in the x-y plane, centred at the origin; bar a along y at x = L/2, z = 0.
// Ring B: the same ring turned into the x-z plane and centred at (L/2, 0, 0): A's bar a passes
// through B's window at its centre, and B's bar b (along z at x = 0) through A's window. Pulling
// B by s along +x moves b to x = s; b and a are perpendicular round bars of radius r, which
// first touch at s_c = L/2 − 2r and then overlap by δ = s − s_c: the max-penetration rule
// (eq. A.2) puts the deepest node of one bar at depth δ into the other, less the sampling
// deficit of the nodes (spacing ~h, so a deficit below h²/(2r) + trilinear error).
#include <cmath>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "granular/contact/level_set_contact.h"
#include "granular/geometry/shape_library.h"
#include "granular/sim/level_set_contacts.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/lsdem/lsdem_test_util.h"

namespace granular {
namespace {

constexpr double kSide = 10e-3;          // L [m]
constexpr double kBarRadius = 0.5e-3;    // r [m]
constexpr double kGridSpacing = 0.125e-3;  // h = r/4 [m]
constexpr int kNodes = 3000;             // ~0.1 mm apart on 40 mm of bar
constexpr double kStiffness = 500.0;     // k_n [N/m]

LevelSetShape RingShape() {
  FrameParameters parameters;
  parameters.edge_length = kSide;
  parameters.bar_radius = kBarRadius;
  return lsdem_test::MakeShape(SquareRing(parameters), kGridSpacing, kNodes);
}

// Force on B (first) from A (second) with B's source frame turned into x-z and centred at
// x_B; quasi-static (no velocities).
Eigen::Vector3d ForceOnB(const LevelSetShape& ring, double x_B) {
  ContactBody b;
  b.shape = &ring;
  const Eigen::Matrix3d into_xz = Eigen::AngleAxisd(dem_test::kPiValue / 2, Eigen::Vector3d::UnitX())
                                      .toRotationMatrix();
  b.pose = lsdem_test::PlaceSourceFrame(ring, into_xz, Eigen::Vector3d(x_B, 0, 0));
  ContactBody a;
  a.shape = &ring;
  a.pose = lsdem_test::PlaceSourceFrame(ring, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const PairParameters params = dem_test::RestitutionContact(kStiffness, 0.5).WithCachedDamping();
  LevelSetContactSettings settings;
  settings.options.rule = LevelSetContactRule::kMaxPenetration;
  std::vector<LevelSetContactRecord> records;
  std::vector<LevelSetContactPoint> scratch;
  return LevelSetPairContact(b, a, params, 1e-3, 1e-5, settings, &records, &scratch).force;
}

TEST(RingInterlockTest, LinkedRingsResistBeingPulledApartFreeRingsDoNot) {
  const LevelSetShape ring = RingShape();
  const double onset = 0.5 * kSide - 2.0 * kBarRadius;  // s_c
  const double x_start = 0.5 * kSide;                   // B centred on A's bar a
  // Linked, with play: no force anywhere short of the onset (bars r/4 apart or more).
  for (const double s : {0.0, 0.3 * onset, 0.6 * onset, onset - 0.25 * kBarRadius}) {
    EXPECT_EQ(ForceOnB(ring, x_start + s).norm(), 0.0) << "s = " << s;
  }
  // Past the onset the contact holds B back (force along −x) and grows with the pull.
  const double deficit = kGridSpacing * kGridSpacing / (2 * kBarRadius) + 0.1 * kGridSpacing;
  double previous = 0.0;
  for (const double overlap : {0.1 * kBarRadius, 0.2 * kBarRadius, 0.3 * kBarRadius}) {
    const Eigen::Vector3d force = ForceOnB(ring, x_start + onset + overlap);
    std::printf("overlap %.3e m: force (%.4e, %.4e, %.4e) N, k_n delta = %.4e N\n", overlap,
                force.x(), force.y(), force.z(), kStiffness * overlap);
    EXPECT_LT(force.x(), 0.0);
    // The deepest node sits up to about one node spacing ℓ ≈ sqrt(4·2πrL / nodes) ≈ 0.2 mm
    // from the crossing point, and the level-set normal there tilts by up to ~ℓ/r off x.
    const double node_spacing = std::sqrt(4 * 2 * dem_test::kPiValue * kBarRadius * kSide / kNodes);
    EXPECT_LT(std::hypot(force.y(), force.z()), node_spacing / kBarRadius * std::abs(force.x()));
    EXPECT_GT(-force.x(), previous);
    EXPECT_LE(-force.x(), kStiffness * (overlap + 0.1 * kGridSpacing));
    EXPECT_GE(-force.x(), kStiffness * (overlap - deficit));
    previous = -force.x();
  }
  // The same ring placed beside A, not linked (B's bars all outside A's): no contact.
  EXPECT_EQ(ForceOnB(ring, 1.5 * kSide).norm(), 0.0);
}

}  // namespace
}  // namespace granular
