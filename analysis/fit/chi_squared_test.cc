#include "analysis/fit/chi_squared.h"

#include <cmath>

#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// Closed forms: dof = 2 gives exp(−x/2); dof = 1 gives erfc(sqrt(x/2)). Both branches of the
// implementation (series below a + 1, continued fraction above) are exercised.
TEST(ChiSquaredSurvival, MatchesClosedForms) {
  for (double x : {0.01, 0.5, 1.0, 2.0, 5.0, 20.0, 80.0}) {
    EXPECT_NEAR(ChiSquaredSurvival(x, 2.0), std::exp(-0.5 * x), 1e-13 * std::exp(-0.5 * x) + 1e-300);
    EXPECT_NEAR(ChiSquaredSurvival(x, 1.0), std::erfc(std::sqrt(0.5 * x)),
                1e-12 * std::erfc(std::sqrt(0.5 * x)) + 1e-300);
  }
}

// Tabulated 0.1 % critical value of χ²(10) is 29.588 (any statistics table).
TEST(ChiSquaredSurvival, TableValue) { EXPECT_NEAR(ChiSquaredSurvival(29.588, 10.0), 1e-3, 1e-6); }

TEST(ChiSquaredSurvival, NonPositiveIsOne) { EXPECT_EQ(ChiSquaredSurvival(0.0, 3.0), 1.0); }

}  // namespace
}  // namespace granular::analysis
