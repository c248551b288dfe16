#include "analysis/fit/least_squares.h"

#include <cmath>
#include <vector>

#include "granular/common/rng.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// Exact data: the solution is exact to round-off of a 2x2 QR solve on O(1) numbers.
constexpr double kRoundOff = 1e-10;
// A correct estimator lands within 3 standard errors of the truth 99.7 % of the time; the
// streams are seeded, so these tests are deterministic.
constexpr double kStandardErrorsAllowed = 3.0;

TEST(LeastSquaresTest, ExactLineIsRecovered) {
  const std::vector<double> x = {0.0, 1.0, 2.0, 3.0};
  const std::vector<double> y = {1.0, 3.0, 5.0, 7.0};
  const FitResult fit = FitStraightLine(x, y).value();
  EXPECT_NEAR(fit.parameters[0], 1.0, kRoundOff);
  EXPECT_NEAR(fit.parameters[1], 2.0, kRoundOff);
  EXPECT_NEAR(fit.chi_squared, 0.0, kRoundOff);
  EXPECT_EQ(fit.degrees_of_freedom, 2);
}

// For a weighted straight line, Var(slope) = 1/Σ w_i (x_i − x̄_w)², x̄_w = Σ w x / Σ w.
TEST(LeastSquaresTest, WeightedCovarianceMatchesClosedForm) {
  const std::vector<double> x = {0.0, 1.0, 2.0, 4.0, 7.0};
  const std::vector<double> y = {0.1, 0.9, 2.2, 3.9, 7.1};
  const std::vector<double> sigma = {0.1, 0.2, 0.1, 0.3, 0.2};
  const FitResult fit = FitStraightLine(x, y, sigma).value();
  double sum_w = 0.0, sum_wx = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sum_w += 1.0 / (sigma[i] * sigma[i]);
    sum_wx += x[i] / (sigma[i] * sigma[i]);
  }
  const double mean_x = sum_wx / sum_w;
  double sxx = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mean_x) * (x[i] - mean_x) / (sigma[i] * sigma[i]);
  }
  EXPECT_NEAR(fit.covariance(1, 1), 1.0 / sxx, kRoundOff / sxx);
  EXPECT_TRUE(fit.weighted);
}

// y = a exp(−x/λ) + noise: LM recovers (a, λ) within 3 standard errors; the standard errors
// are estimated from the scatter (no σ given).
TEST(LeastSquaresTest, LevenbergMarquardtRecoversExponential) {
  constexpr double kAmplitude = 2.0, kLength = 3.0, kNoise = 0.01;
  Rng rng(2024);
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(0.25 * i);
    y.push_back(kAmplitude * std::exp(-x.back() / kLength) + rng.Normal(0.0, kNoise));
  }
  const ModelWithGradient model = [](double xi, const Eigen::VectorXd& p, Eigen::VectorXd* g) {
    const double e = std::exp(-xi / p[1]);
    (*g)[0] = e;
    (*g)[1] = p[0] * e * xi / (p[1] * p[1]);
    return p[0] * e;
  };
  Eigen::VectorXd initial(2);
  initial << 1.0, 1.0;
  const FitResult fit = LevenbergMarquardt(model, x, y, {}, initial).value();
  EXPECT_NEAR(fit.parameters[0], kAmplitude, kStandardErrorsAllowed * fit.standard_errors[0]);
  EXPECT_NEAR(fit.parameters[1], kLength, kStandardErrorsAllowed * fit.standard_errors[1]);
  // The scatter estimate of the noise is close to the true σ (χ²/dof ≈ σ² within ~25 %).
  EXPECT_NEAR(std::sqrt(fit.chi_squared / fit.degrees_of_freedom), kNoise, 0.25 * kNoise);
}

TEST(LeastSquaresTest, BadInputIsAnError) {
  EXPECT_FALSE(FitStraightLine({1.0, 2.0}, {1.0, 2.0}).ok());               // n <= p
  EXPECT_FALSE(FitStraightLine({1.0, 2.0, 3.0}, {1.0, 2.0}).ok());          // sizes
  EXPECT_FALSE(FitStraightLine({1.0, 1.0, 1.0}, {1.0, 2.0, 3.0}).ok());     // rank
  EXPECT_FALSE(FitStraightLine({1.0, 2.0, 3.0}, {1.0, 2.0, 3.0}, {1.0, 0.0, 1.0}).ok());
}

}  // namespace
}  // namespace granular::analysis
