// Two Chapter 4 octahedral frames hooked together resist being pulled apart; two frames placed
// apart do not (thesis Ch. 4: interlocking gives the granular sheet its tensile resistance).
//
// Hooked pose, derived from the frame geometry (shape_library.h): frame A has vertices ±a e_i,
// a = L/√2, and bar e_A from a e_x to a e_y (midpoint p = (a/2, a/2, 0), direction
// t = (−1, 1, 0)/√2). Frame B (the same frame) is placed so that one of its triangular faces T_B
// lies in the plane through p perpendicular to e_A with its incentre at p: A's bar threads B's
// face window through the window centre, perpendicular to it, with clearance ρ − 2r to T_B's
// bars (window inradius ρ = L/(2√3) = 2.89 mm, r = 0.5 mm). In that plane T_B is turned so that
// one vertex points at A's centre (along −w, w = (1, 1, 0)/√2) and the opposite edge lies
// outside A beyond e_A; with the opposite turn (an edge towards A's centre) B's bars next to
// T_B's outer vertices would clash with A's bars (centre lines 0.58 mm < 2r apart).
// The pull moves B along d = (x_B − x_A)/|x_B − x_A|. The geometric onset s_c is where the bar
// centre lines of the two frames first come within 2r (bisection on their minimum distance D(s));
// past it the centre-line overlap δ_g(s) = 2r − D(s) is what the max-penetration contact
// (eq. A.2) should see, F = k_n δ_g against the pull, less the node-sampling deficit and within
// the level set's grid error (bounds at the pull loop).
// The start is checked overlap-free from the bar centre lines (every pair of bars farther apart
// than 2r plus a margin of grid cells) and by the contact detection itself.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "granular/contact/level_set_contact.h"
#include "granular/geometry/shape_library.h"
#include "granular/sim/dem_system.h"
#include "granular/sim/level_set_contacts.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/lsdem/lsdem_test_util.h"

namespace granular {
namespace {

constexpr double kEdge = 10e-3;          // L [m], shape_library default
constexpr double kBarRadius = 0.5e-3;    // r [m]
constexpr double kGridSpacing = 0.25e-3;  // h = r/2 [m]
constexpr int kNodes = 6000;             // ~0.25 mm node spacing on 120 mm of bar
constexpr double kDensity = 1200.0;      // [kg/m³] (a printed polymer)
constexpr double kStiffness = 500.0;     // k_n [N/m]

struct FramePose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

// The 12 bar centre lines of the octahedral frame in its body frame (as OctahedralFrame).
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> BarsInBody() {
  const double a = kEdge / std::sqrt(2.0);
  const std::vector<Eigen::Vector3d> v = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0},
                                          {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bars;
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      if (i / 2 != j / 2) bars.emplace_back(v[i], v[j]);
    }
  }
  return bars;
}

double PointSegmentDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q - p;
  const double s = std::clamp((x - p).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (x - p - s * d).norm();
}

// Smallest distance between a bar centre line of A (at the identity pose) and one of B.
// Sampling one segment at L/2000 with the exact point-segment distance for the other: the
// sampled minimum exceeds the true one by at most (L/4000)²/(2 × 2r) ~ 6e-9 m.
double MinimumBarDistance(const FramePose& b) {
  const auto bars = BarsInBody();
  double minimum = 1.0;
  constexpr int kSamples = 2000;
  for (const auto& [pa, qa] : bars) {
    for (const auto& [pb0, qb0] : bars) {
      const Eigen::Vector3d pb = b.rotation * pb0 + b.position;
      const Eigen::Vector3d qb = b.rotation * qb0 + b.position;
      for (int k = 0; k <= kSamples; ++k) {
        const Eigen::Vector3d x = pa + (qa - pa) * (static_cast<double>(k) / kSamples);
        minimum = std::min(minimum, PointSegmentDistance(x, pb, qb));
      }
    }
  }
  return minimum;
}

// Frame B's pose for the hooked configuration (header). `side` = ±1 picks on which side of the
// plane of T_B frame B's body lies.
FramePose HookedPose(double side) {
  const double a = kEdge / std::sqrt(2.0);
  const Eigen::Vector3d p(0.5 * a, 0.5 * a, 0.0);
  const Eigen::Vector3d w = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Vector3d t = Eigen::Vector3d(-1, 1, 0).normalized();
  // Body frame of B: face (a e_x, a e_y, a e_z) with outward normal n_B, and u_B the in-face
  // direction from the midpoint of edge (a e_x, a e_y) towards the opposite vertex a e_z.
  const Eigen::Vector3d n_B = Eigen::Vector3d(1, 1, 1).normalized();
  const Eigen::Vector3d u_B = Eigen::Vector3d(-1, -1, 2).normalized();
  Eigen::Matrix3d body, world;
  body << n_B, u_B, n_B.cross(u_B);
  // n_B -> ±t (T_B perpendicular to e_A), u_B -> u (in T_B's plane).
  // Turn T_B by 60° in its plane about its incentre: a vertex towards A's centre (header).
  const Eigen::Vector3d u = Eigen::AngleAxisd(dem_test::kPiValue / 3.0, t) * w;
  world << side * t, u, (side * t).cross(u);
  FramePose pose;
  pose.rotation = world * body.transpose();
  const Eigen::Vector3d incentre_B = (a / 3.0) * Eigen::Vector3d::Ones();
  pose.position = p - pose.rotation * incentre_B;
  return pose;
}

Pose ToPose(const LevelSetShape& shape, const FramePose& pose) {
  return lsdem_test::PlaceSourceFrame(shape, pose.rotation, pose.position);
}

LevelSetShape FrameShape() {
  FrameParameters parameters;
  parameters.edge_length = kEdge;
  parameters.bar_radius = kBarRadius;
  return lsdem_test::MakeShape(OctahedralFrame(parameters), kGridSpacing, kNodes);
}

// The level set describes the bars of BarsInBody: φ ≈ 0 on a bar's surface (distance r from
// its axis), within the trilinear error on a grid of h = r/2.
void CheckShapeMatchesBars(const LevelSetShape& shape) {
  for (const auto& [p, q] : BarsInBody()) {
    const Eigen::Vector3d mid = 0.5 * (p + q);
    const Eigen::Vector3d out_S = mid + kBarRadius * mid.normalized();
    const Eigen::Vector3d out_B = shape.rotation_SB.transpose() * (out_S - shape.centroid_S);
    ASSERT_NEAR(shape.level_set.Value(out_B), 0.0, 0.1 * kGridSpacing)
        << "bar at " << mid.transpose();
  }
}

// Contact force on B along the pull direction w, quasi-static (no velocities), at pull `s`.
Eigen::Vector3d PullDirection(const FramePose& b) { return b.position.normalized(); }

FramePose Pulled(const FramePose& b, const Eigen::Vector3d& d, double s) {
  FramePose moved = b;
  moved.position += s * d;
  return moved;
}

// Geometric onset s_c of a pull of B along `d`: the first s at which the bar centre-line
// distance D(s) falls below 2r (linked frames cannot separate, so it does within one edge
// length; D is not monotone beyond, where centre lines pass through each other). Scanned in
// r/4 steps, then bisection to 1e-9 m.
double GeometricOnset(const FramePose& b, const Eigen::Vector3d& d) {
  double lo = 0.0, hi = 0.0;
  while (MinimumBarDistance(Pulled(b, d, hi)) > 2.0 * kBarRadius) {
    lo = hi;
    hi += 0.25 * kBarRadius;
    if (hi > kEdge) {
      ADD_FAILURE() << "frames separate without touching: not hooked";
      return -1.0;
    }
  }
  while (hi - lo > 1e-9) {
    const double mid = 0.5 * (lo + hi);
    (MinimumBarDistance(Pulled(b, d, mid)) > 2.0 * kBarRadius ? lo : hi) = mid;
  }
  return lo;
}

// Contact force on B (first) from A (second, at the source pose) along `d`, quasi-static (no
// velocities), with B pulled by `s` along d.
Eigen::Vector3d PullForce(const LevelSetShape& shape, const FramePose& b,
                          const Eigen::Vector3d& d, double s, int* points) {
  ContactBody first;  // B
  first.shape = &shape;
  first.pose = ToPose(shape, Pulled(b, d, s));
  ContactBody second;  // A
  second.shape = &shape;
  second.pose = ToPose(shape, FramePose());
  PairParameters params = dem_test::RestitutionContact(kStiffness, 0.5);
  params = params.WithCachedDamping();
  LevelSetContactSettings settings;
  settings.options.rule = LevelSetContactRule::kMaxPenetration;
  std::vector<LevelSetContactRecord> records;
  std::vector<LevelSetContactPoint> scratch;
  const LevelSetContactResult result =
      LevelSetPairContact(first, second, params, 1e-3, 1e-5, settings, &records, &scratch);
  *points = static_cast<int>(records.size());
  return result.force;
}

TEST(FrameInterlockTest, HookedFramesResistPullApartFreeFramesDoNot) {
  const LevelSetShape shape = FrameShape();
  CheckShapeMatchesBars(shape);
  // The side of T_B on which B's body lies: both are hooked; take the one with more clearance.
  const FramePose plus = HookedPose(1.0), minus = HookedPose(-1.0);
  const double clearance_plus = MinimumBarDistance(plus) - 2.0 * kBarRadius;
  const double clearance_minus = MinimumBarDistance(minus) - 2.0 * kBarRadius;
  const FramePose hooked = clearance_plus >= clearance_minus ? plus : minus;
  const double clearance = std::max(clearance_plus, clearance_minus);
  const Eigen::Vector3d d = PullDirection(hooked);
  const double onset = GeometricOnset(hooked, d);  // s_c
  std::printf("clearance at start: %.4f mm (side +), %.4f mm (side -); geometric onset s_c = "
              "%.4f mm\n",
              1e3 * clearance_plus, 1e3 * clearance_minus, 1e3 * onset);
  // Overlap-free with a margin of two grid cells (the trilinear φ error is far below h).
  ASSERT_GT(clearance, 2.0 * kGridSpacing);
  const FramePose apart = Pulled(hooked, d, 3.0 * kEdge);
  ASSERT_GT(MinimumBarDistance(apart), 2.0 * kBarRadius + kEdge);

  int points = 0;
  ASSERT_EQ(PullForce(shape, hooked, d, 0.0, &points).norm(), 0.0);
  ASSERT_EQ(points, 0) << "hooked start overlaps";
  // Node-sampling deficit: the deepest node lies up to about one mean node spacing
  // Δ = sqrt(A / N) from the deepest point of a bar surface of radius r (across the bar), which
  // costs up to Δ²/(2r) of overlap. Grid error of the trilinear φ near a bar: ~h²/(8r)
  // = 0.016 mm either way.
  const double spacing = std::sqrt(shape.mass_properties.surface_area / kNodes);
  const double kNodeDeficit = spacing * spacing / (2.0 * kBarRadius);
  constexpr double kGridError = 0.016e-3;
  std::printf("node spacing %.3f mm, deficit bound %.4f mm\n", 1e3 * spacing,
              1e3 * kNodeDeficit);
  // Prescribed pull s from 0 to s_c + 0.6 mm in 0.05 mm steps (further on, the crossing point
  // runs towards the bars' joints, where the single deepest node may switch to another bar).
  constexpr double kPullStep = 0.05e-3;
  const int steps = static_cast<int>((onset + 0.6e-3) / kPullStep) + 1;
  double first_contact = -1.0, first_force = 0.0, last_force = 0.0, last_overlap = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double s = k * kPullStep;
    const Eigen::Vector3d f_hooked = PullForce(shape, hooked, d, s, &points);
    const Eigen::Vector3d f_apart = PullForce(shape, apart, d, s, &points);
    EXPECT_EQ(f_apart.norm(), 0.0) << "s = " << s;
    const double overlap =
        std::max(0.0, 2.0 * kBarRadius - MinimumBarDistance(Pulled(hooked, d, s)));
    const double magnitude = f_hooked.norm();
    if (magnitude > 0.0 && first_contact < 0.0) {
      first_contact = s;
      first_force = magnitude;
    }
    // The force resists the pull, with the centre-line overlap up to the deficit and grid error.
    EXPECT_LE(f_hooked.dot(d), 0.0) << "s = " << s;
    EXPECT_LE(magnitude, kStiffness * (overlap + kGridError)) << "s = " << s;
    EXPECT_GE(magnitude, kStiffness * (overlap - kNodeDeficit - kGridError)) << "s = " << s;
    last_force = magnitude;
    last_overlap = overlap;
    if (k % 5 == 0 || std::abs(s - onset) < kPullStep) {
      std::printf("s = %.3f mm: centre-line overlap %.4f mm, |F_hooked| = %.4e N (k δ_g = "
                  "%.4e N), F_hooked.d = %.4e N, |F_apart| = %.1e N\n",
                  1e3 * s, 1e3 * overlap, magnitude, kStiffness * overlap, f_hooked.dot(d),
                  f_apart.norm());
    }
  }
  // Force rises with separation: from first touch to the end of the pull it grows by at least
  // k (δ_g(end) − deficit), and the LS contact starts no earlier than the grid error and
  // no later than the deficit allows after the geometric onset.
  ASSERT_GT(first_contact, 0.0);
  EXPECT_GT(last_force, first_force + kStiffness * (last_overlap - kNodeDeficit - kGridError) -
                            kStiffness * kPullStep);
  EXPECT_GT(last_overlap, 4.0 * kNodeDeficit);  // the pull went well into contact
  std::printf("LS first contact at s = %.3f mm (geometric s_c = %.4f mm)\n", 1e3 * first_contact,
              1e3 * onset);
  EXPECT_GE(first_contact, onset - kPullStep);
  EXPECT_LE(first_contact, onset + 2.0 * kPullStep + 4.0 * (kNodeDeficit + kGridError));
}

// In the stepping loop: frame A is fixed, frame B is free and pulled along w by a body force
// (gravity g w). Hooked, B falls through the gap s_c and is caught by A's bar; free, B falls
// as ½ g t². Run for 0.1 s (B would travel 49 mm unhooked).
TEST(FrameInterlockTest, HookedFrameHangsFreeFrameFalls) {
  const ShapeTable table = lsdem_test::MakeTable({FrameShape()});
  const LevelSetShape& shape = (*table)[0];
  const double mass = lsdem_test::ShapeMass(shape, kDensity);
  constexpr double kGravity = 9.81;       // [m/s²]
  constexpr double kDuration = 0.1;       // [s]
  const FramePose plus = HookedPose(1.0), minus = HookedPose(-1.0);
  const FramePose hooked =
      MinimumBarDistance(plus) >= MinimumBarDistance(minus) ? plus : minus;
  const Eigen::Vector3d w = PullDirection(hooked);
  const double onset = GeometricOnset(hooked, w);
  for (const bool is_hooked : {true, false}) {
    FramePose b = hooked;
    if (!is_hooked) b.position += 3.0 * kEdge * w;
    SystemSettings settings;
    settings.dimension = 3;
    settings.gravity = kGravity * w;
    settings.box = dem_test::OpenBox(0.2);
    // t_c = π sqrt(m / k) (A fixed): 40 steps per contact period.
    settings.time_step = dem_test::kPiValue * std::sqrt(mass / kStiffness) / 40.0;
    settings.neighbor_skin = 1e-3;
    settings.threads = 1;
    settings.level_set_contact.options.rule = LevelSetContactRule::kMaxPenetration;
    Particles particles;
    const Pose pose_a = ToPose(shape, FramePose()), pose_b = ToPose(shape, b);
    lsdem_test::AddBody(*table, 0, 1, pose_a.position_W, pose_a.orientation_WB, kDensity,
                        &particles, 1.0, Particles::kStaticGroup);
    lsdem_test::AddBody(*table, 0, 2, pose_b.position_W, pose_b.orientation_WB, kDensity,
                        &particles);
    PairParameters params = dem_test::RestitutionContact(kStiffness, 0.3);
    params.tangential_stiffness = 0.5 * kStiffness;
    params.sliding_friction = 0.3;
    DemSystem system(settings, std::move(particles), {}, dem_test::UniformPairTable(1, params),
                     table);
    system.Initialize();
    const int64_t steps = static_cast<int64_t>(kDuration / settings.time_step);
    double max_pull = 0.0;
    for (int64_t step = 0; step < steps; ++step) {
      const absl::Status status = system.Step();
      ASSERT_TRUE(status.ok()) << status;
      const int32_t j = dem_test::IndexOfId(system.particles(), 2);
      max_pull =
          std::max(max_pull, (system.particles().position[j] - pose_b.position_W).dot(w));
    }
    const int32_t j = dem_test::IndexOfId(system.particles(), 2);
    const double pull = (system.particles().position[j] - pose_b.position_W).dot(w);
    const double t = system.time();
    std::printf("%s: %lld steps, pull at t = %.3f s: %.4f mm (max %.4f mm; s_c = %.4f mm, "
                "free fall %.3f mm)\n",
                is_hooked ? "hooked" : "apart", static_cast<long long>(steps), t, 1e3 * pull,
                1e3 * max_pull, 1e3 * onset, 0.5e3 * kGravity * t * t);
    if (is_hooked) {
      // Caught: B moves along w by the gap s_c, plus the static overlap m g / k (~3 µm) and
      // what swinging about the contact point lets its centre travel once the bars slide
      // (measured 0.7 mm); bound s_c + 2r + m g / k. Unhooked it would be 49 mm.
      EXPECT_LT(max_pull, onset + 2.0 * kBarRadius + mass * kGravity / kStiffness);
      EXPECT_GT(pull, 0.5 * onset);  // it did fall onto A's bar
    } else {
      // Free fall: velocity Verlet is exact for a constant force, up to rounding.
      EXPECT_NEAR(pull, 0.5 * kGravity * t * t, 1e-9);
    }
  }
}

}  // namespace
}  // namespace granular
