// The steady-window rule against series whose half-window means are known in closed form.
#include "granular/sim/steady_window.h"

#include <cmath>
#include <limits>
#include <vector>

#include "gtest/gtest.h"

namespace granular {
namespace {

const Eigen::Vector3d kDown(0.0, 0.0, -9.81);

// A point at angle phi from the downward vertical, turned about +x: (0, r sin phi, -r cos phi).
Eigen::Vector3d AtAngle(double phi_deg, double radius, double axial) {
  const double phi = phi_deg * M_PI / 180.0;
  return Eigen::Vector3d(axial, radius * std::sin(phi), -radius * std::cos(phi));
}

TEST(TiltAboutAxisDegTest, ReadsTheAngleFromTheDownwardVertical) {
  const Eigen::Vector3d axis(2.0, 0.0, 0.0);  // not unit on purpose
  for (double phi : {0.0, 12.5, 30.0, -41.0, 135.0}) {
    EXPECT_NEAR(TiltAboutAxisDeg(AtAngle(phi, 0.02, 0.7), Eigen::Vector3d::Zero(), axis, kDown),
                phi, 1e-12);
    EXPECT_NEAR(TiltAboutAxisDeg(AtAngle(phi, 0.02, 0.0), Eigen::Vector3d::Zero(), -axis, kDown),
                -phi, 1e-12);
  }
  // About an axis through another point, with gravity not normal to the axis.
  const Eigen::Vector3d centre(0.3, -0.1, 0.2);
  const Eigen::Vector3d tilted_gravity(-4.0, 0.0, -9.0);
  EXPECT_NEAR(TiltAboutAxisDeg(centre + AtAngle(25.0, 0.05, -0.4), centre, axis, tilted_gravity),
              25.0, 1e-12);
}

TEST(TiltAboutAxisDegTest, HalfFilledDrumCentreOfMassSitsAtTheSurfaceAngle) {
  // The centre of mass of a half disc whose flat side is tilted by theta lies on the normal to
  // that side through the axis, 4R/(3 pi) from it: a tilt of theta. Summed here from area cells.
  const double radius = 0.05, theta = 27.0 * M_PI / 180.0;
  const Eigen::Vector2d surface_normal(-std::sin(theta), std::cos(theta));  // points out of the bed
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  double area = 0.0;
  const int cells = 800;
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const Eigen::Vector2d p(-radius + (i + 0.5) * 2 * radius / cells,
                              -radius + (j + 0.5) * 2 * radius / cells);
      if (p.norm() > radius || p.dot(surface_normal) > 0.0) continue;
      weighted += p;
      area += 1.0;
    }
  }
  const Eigen::Vector2d centre = weighted / area;
  EXPECT_NEAR(centre.norm(), 4.0 * radius / (3.0 * M_PI), 1e-4 * radius);
  EXPECT_NEAR(TiltAboutAxisDeg(Eigen::Vector3d(0.0, centre.x(), centre.y()),
                               Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), kDown),
              27.0, 0.05);
}

struct Series {
  std::vector<double> times, tilt, energy;
};

// Samples every dt from t = 0 to t_last.
template <typename Tilt, typename Energy>
Series Sampled(double dt, int count, Tilt tilt, Energy energy) {
  Series s;
  for (int k = 0; k < count; ++k) {
    s.times.push_back(k * dt);
    s.tilt.push_back(tilt(k * dt));
    s.energy.push_back(energy(k * dt));
  }
  return s;
}

TEST(TrailingWindowChangeTest, LinearDriftChangesByHalfTheWindowTimesTheRate) {
  // With 2m samples in the window the half means are m samples apart: rate * window / 2 exactly.
  const double dt = 0.05, rate = 0.8;  // deg/s
  const Series s = Sampled(dt, 201, [&](double t) { return 20.0 + rate * t; },
                           [](double) { return 3.0; });
  const double window = 40 * dt;
  const auto change = TrailingWindowChange(s.times, s.tilt, s.energy, window);
  ASSERT_TRUE(change.has_value());
  EXPECT_EQ(change->earlier_samples, 20);
  EXPECT_EQ(change->later_samples, 20);
  EXPECT_NEAR(change->tilt_change_deg, rate * window / 2, 1e-10);
  EXPECT_NEAR(change->kinetic_energy_relative_change, 0.0, 1e-15);
  EXPECT_TRUE(IsSteady(*change, 0.81, 1e-12));
  EXPECT_FALSE(IsSteady(*change, 0.79, 1e-12));
}

TEST(TrailingWindowChangeTest, EnergyStepBetweenTheHalvesReadsAsItsRatio) {
  const double dt = 0.01;
  // The energy falls from 5 to 4 J halfway through the last window of 0.4 s (t_last = 1).
  const Series s = Sampled(dt, 101, [](double) { return 30.0; },
                           [](double t) { return t <= 0.8 + 1e-9 ? 5.0 : 4.0; });
  const auto change = TrailingWindowChange(s.times, s.tilt, s.energy, 0.4);
  ASSERT_TRUE(change.has_value());
  EXPECT_NEAR(change->kinetic_energy_relative_change, -0.2, 1e-12);
  EXPECT_NEAR(change->tilt_change_deg, 0.0, 1e-12);
  EXPECT_TRUE(IsSteady(*change, 1.0, 0.2 + 1e-12));
  EXPECT_FALSE(IsSteady(*change, 1.0, 0.19));
}

TEST(TrailingWindowChangeTest, ExponentialRelaxationBecomesSteadyWhereTheClosedFormSays) {
  // tilt = A exp(-t / tau): the half means of a window 2h ending at t are
  // A e^{-t/tau} (tau/h)(e^{h/tau} - 1) and that times e^{h/tau}, so (sampled densely) the change
  // is -A e^{-t/tau} (tau/h)(e^{h/tau} - 1)^2 and first passes a 1 deg test at
  // t* = tau ln(A (tau/h)(e^{h/tau} - 1)^2 / 1 deg).
  const double dt = 1e-4, amplitude = 12.0, tau = 0.5, window = 0.6, h = 0.5 * window;
  const double factor = amplitude * (tau / h) * std::pow(std::exp(h / tau) - 1.0, 2);
  const double t_star = tau * std::log(factor / 1.0);
  ASSERT_GT(t_star, window);  // the window fits before t*
  const Series s = Sampled(dt, 40001, [&](double t) { return amplitude * std::exp(-t / tau); },
                           [](double) { return 1.0; });
  double first_steady = -1.0;
  for (size_t n = 1; n <= s.times.size(); n += 10) {
    const std::vector<double> times(s.times.begin(), s.times.begin() + n);
    const std::vector<double> tilt(s.tilt.begin(), s.tilt.begin() + n);
    const std::vector<double> energy(s.energy.begin(), s.energy.begin() + n);
    const auto change = TrailingWindowChange(times, tilt, energy, window);
    if (change.has_value() && IsSteady(*change, 1.0, 0.2)) {
      first_steady = times.back();
      break;
    }
  }
  EXPECT_NEAR(first_steady, t_star, 2e-3);
}

TEST(TrailingWindowChangeTest, NeedsAWholeWindowAndTwoSamplesPerHalf) {
  const Series s = Sampled(0.1, 11, [](double t) { return t; }, [](double) { return 1.0; });
  EXPECT_FALSE(TrailingWindowChange(s.times, s.tilt, s.energy, 1.01).has_value());  // too short
  EXPECT_TRUE(TrailingWindowChange(s.times, s.tilt, s.energy, 1.0).has_value());
  EXPECT_FALSE(TrailingWindowChange(s.times, s.tilt, s.energy, 0.25).has_value());  // 1 + 1 samples
  EXPECT_TRUE(TrailingWindowChange(s.times, s.tilt, s.energy, 0.4).has_value());
  EXPECT_FALSE(TrailingWindowChange({}, {}, {}, 1.0).has_value());
  EXPECT_FALSE(TrailingWindowChange(s.times, s.tilt, {1.0}, 0.4).has_value());
}

TEST(TrailingWindowChangeTest, EnergyFromRestIsNeverSteady) {
  const Series s = Sampled(0.1, 11, [](double) { return 0.0; },
                           [](double t) { return t > 0.85 ? 1e-6 : 0.0; });
  const auto change = TrailingWindowChange(s.times, s.tilt, s.energy, 0.4);
  ASSERT_TRUE(change.has_value());
  EXPECT_EQ(change->kinetic_energy_relative_change, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(IsSteady(*change, 1.0, 1e9));
  const Series rest = Sampled(0.1, 11, [](double) { return 0.0; }, [](double) { return 0.0; });
  EXPECT_TRUE(IsSteady(*TrailingWindowChange(rest.times, rest.tilt, rest.energy, 0.4), 1.0, 0.2));
}

}  // namespace
}  // namespace granular
