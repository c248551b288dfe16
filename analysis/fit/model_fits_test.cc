#include "analysis/fit/model_fits.h"

#include <cmath>
#include <vector>

#include "granular/common/rng.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// A correct estimator lands within 3 standard errors 99.7 % of the time (seeded streams, so
// deterministic).
constexpr double kStandardErrorsAllowed = 3.0;

// Thesis Fig. 3.5(a) parameters.
constexpr double kMuS = 0.4148, kB = 0.8628;
constexpr double kMu1 = 0.4089, kMu2 = 0.7643, kI0 = 0.279;
// Scatter of μ data in Fig. 3.5(a) is a few 1e-3.
constexpr double kMuNoise = 0.004;

// I log-spaced over [1e-3, i_max], the dense/collisional range of Fig. 3.5(a).
std::vector<double> InertialNumbers(int count, double i_max) {
  std::vector<double> i_values;
  for (int k = 0; k < count; ++k) {
    i_values.push_back(1e-3 * std::pow(i_max / 1e-3, static_cast<double>(k) / (count - 1)));
  }
  return i_values;
}

TEST(ModelFitsTest, LinearMuIRecoveredWithinStandardErrors) {
  Rng rng(31);
  const std::vector<double> i_values = InertialNumbers(60, 0.3);
  std::vector<double> mu, sigma;
  for (const double i : i_values) {
    mu.push_back(kMuS + kB * i + rng.Normal(0.0, kMuNoise));
    sigma.push_back(kMuNoise);
  }
  const LinearMuIFit fit = FitLinearMuI(i_values, mu, sigma).value();
  EXPECT_NEAR(fit.mu_s.value, kMuS, kStandardErrorsAllowed * fit.mu_s.standard_error);
  EXPECT_NEAR(fit.b.value, kB, kStandardErrorsAllowed * fit.b.standard_error);
  EXPECT_GT(fit.mu_s.standard_error, 0.0);
}

// Calibration of the standard errors: over many synthetic data sets, |p̂ − p| < SE should hold
// 68.3 % of the time. With 400 trials the binomial sd is 2.3 %, so [0.60, 0.77] is a ±3.5 sd band.
TEST(ModelFitsTest, LinearMuIStandardErrorsAreCalibrated) {
  constexpr int kTrials = 400;
  Rng rng(77);
  const std::vector<double> i_values = InertialNumbers(30, 0.3);
  int within = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<double> mu;
    for (const double i : i_values) mu.push_back(kMuS + kB * i + rng.Normal(0.0, kMuNoise));
    const LinearMuIFit fit = FitLinearMuI(i_values, mu).value();  // SE from scatter
    within += std::abs(fit.b.value - kB) < fit.b.standard_error;
  }
  const double fraction = static_cast<double>(within) / kTrials;
  EXPECT_GT(fraction, 0.60);
  EXPECT_LT(fraction, 0.77);
}

TEST(ModelFitsTest, NonLinearMuIWithFixedI0Recovered) {
  Rng rng(5);
  const std::vector<double> i_values = InertialNumbers(60, 0.3);
  std::vector<double> mu;
  for (const double i : i_values) {
    mu.push_back(kMu1 + (kMu2 - kMu1) / (1.0 + kI0 / i) + rng.Normal(0.0, kMuNoise));
  }
  const NonLinearMuIFit fit = FitNonLinearMuI(i_values, mu, {}, kI0).value();
  EXPECT_TRUE(fit.i_0_fixed);
  EXPECT_NEAR(fit.mu_1.value, kMu1, kStandardErrorsAllowed * fit.mu_1.standard_error);
  EXPECT_NEAR(fit.mu_2.value, kMu2, kStandardErrorsAllowed * fit.mu_2.standard_error);
}

// With I spanning well past I_0, all three parameters are identifiable.
TEST(ModelFitsTest, NonLinearMuIWithFreeI0Recovered) {
  Rng rng(6);
  const std::vector<double> i_values = InertialNumbers(80, 5.0);
  std::vector<double> mu, sigma;
  for (const double i : i_values) {
    mu.push_back(kMu1 + (kMu2 - kMu1) / (1.0 + kI0 / i) + rng.Normal(0.0, kMuNoise));
    sigma.push_back(kMuNoise);
  }
  const NonLinearMuIFit fit = FitNonLinearMuI(i_values, mu, sigma).value();
  EXPECT_FALSE(fit.i_0_fixed);
  EXPECT_NEAR(fit.mu_1.value, kMu1, kStandardErrorsAllowed * fit.mu_1.standard_error);
  EXPECT_NEAR(fit.mu_2.value, kMu2, kStandardErrorsAllowed * fit.mu_2.standard_error);
  EXPECT_NEAR(fit.i_0.value, kI0, kStandardErrorsAllowed * fit.i_0.standard_error);
  EXPECT_FALSE(FitNonLinearMuI({0.0, 0.1, 0.2}, {0.4, 0.5, 0.6}).ok());  // I = 0
}

// Ch. 4: E_f = A ⟨Z⟩^α with α = 3 and 5 % noise; zero-pressure points (⟨Z⟩ < 2, membrane
// dominated) sit far off the law and must be excluded.
TEST(ModelFitsTest, FlexuralPowerLawExcludesZeroPressurePoints) {
  constexpr double kPrefactor = 1.5e4;  // [Pa]
  constexpr double kExponent = 3.0;
  constexpr double kRelativeNoise = 0.05;
  Rng rng(9);
  std::vector<double> z, e, pressure, sigma;
  for (int k = 0; k < 24; ++k) {
    const double zk = 2.5 + 0.15 * k;
    const double ek = kPrefactor * std::pow(zk, kExponent);
    z.push_back(zk);
    e.push_back(ek * (1.0 + rng.Normal(0.0, kRelativeNoise)));
    sigma.push_back(kRelativeNoise * ek);
    pressure.push_back(1e4 + 1e3 * k);
  }
  for (const double zk : {1.2, 1.5, 1.8}) {
    z.push_back(zk);
    e.push_back(10.0 * kPrefactor * std::pow(zk, kExponent));
    sigma.push_back(0.05 * e.back());
    pressure.push_back(0.0);
  }
  const PowerLawFit fit = FitFlexuralModulusPowerLaw(z, e, pressure, sigma).value();
  EXPECT_EQ(fit.points_used, 24);
  EXPECT_NEAR(fit.exponent.value, kExponent, kStandardErrorsAllowed * fit.exponent.standard_error);
  EXPECT_NEAR(fit.prefactor.value, kPrefactor,
              kStandardErrorsAllowed * fit.prefactor.standard_error);
  EXPECT_FALSE(FitPowerLaw({1.0, -2.0, 3.0}, {1.0, 2.0, 3.0}).ok());
}

}  // namespace
}  // namespace granular::analysis
