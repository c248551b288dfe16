// chi_squared.h -- the χ² distribution's survival function, for goodness-of-fit p-values.
#ifndef ANALYSIS_FIT_CHI_SQUARED_H_
#define ANALYSIS_FIT_CHI_SQUARED_H_

namespace granular::analysis {

// Regularised upper incomplete gamma Q(a, x) = Γ(a, x)/Γ(a), a > 0, x >= 0 (series for
// x < a + 1, Lentz continued fraction otherwise; Numerical Recipes §6.2), relative error ~1e-14.
double RegularisedUpperGamma(double a, double x);

// P(X >= chi_squared) for X ~ χ²(dof): Q(dof/2, chi_squared/2). dof > 0; returns 1 for
// chi_squared <= 0.
double ChiSquaredSurvival(double chi_squared, double dof);

}  // namespace granular::analysis

#endif  // ANALYSIS_FIT_CHI_SQUARED_H_
