#include "studies/sim2real/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <numeric>

#include "Eigen/Dense"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "analysis/fit/chi_squared.h"

namespace granular::sim2real {
namespace {

constexpr int kGridPointsOneParameter = 401;
constexpr int kGridPointsPerAxis = 41;     // k >= 2: 41^k grid, then coordinate refinement
constexpr int kRefineRounds = 4;
constexpr double kBoundFraction = 0.01;    // "at a bound": within 1 % of the hull's width
constexpr double kAmbiguousDeltaAic = 2.0; // Burnham & Anderson: ΔAIC < 2 is no evidence
// Sequential design: the best `kRefinedCandidates` candidates (those whose surrogate fit is
// consistent first, then any that lowers χ², by AIC) are run at their fitted point (K seeds,
// calibration conditions), the run added to the surrogate, and refitted, up to kMaxRefinements
// times or until the fit moves less than kConvergedFraction of the hull width (and of half its
// σ) in every parameter; the candidate reports its best verified point (the incumbent).
constexpr int kRefinedCandidates = 3;
constexpr int kMaxRefinements = 5;
constexpr double kConvergedFraction = 0.02;
// Correlation length of the discrepancy correction, in hull widths.
constexpr double kCorrectionLength = 0.25;

// Rows grouped by condition, with their requests in the row order.
struct ConditionRows {
  std::vector<int> rows;
  std::vector<ObservableRequest> requests;
};

using Predictions = std::vector<double>;  // one per measurement row

// Mean over seeds of every row.
absl::StatusOr<std::vector<Predictions>> RunSeeds(
    Simulator& simulator, const std::map<std::string, ConditionRows>& by_condition, int rows,
    const EffectSetting& setting, uint64_t first_seed, int seeds) {
  std::vector<Predictions> out(seeds, Predictions(rows, 0.0));
  for (int k = 0; k < seeds; ++k) {
    for (const auto& [condition, group] : by_condition) {
      auto values = simulator.Run(condition, setting, first_seed + k, group.requests);
      if (!values.ok()) return values.status();
      for (size_t i = 0; i < group.rows.size(); ++i) out[k][group.rows[i]] = (*values)[i];
    }
  }
  return out;
}

Predictions Mean(const std::vector<Predictions>& runs) {
  Predictions m(runs.front().size(), 0.0);
  for (const Predictions& r : runs)
    for (size_t i = 0; i < m.size(); ++i) m[i] += r[i] / runs.size();
  return m;
}

Predictions SampleSd(const std::vector<Predictions>& runs, const Predictions& mean) {
  Predictions sd(mean.size(), 0.0);
  for (const Predictions& r : runs)
    for (size_t i = 0; i < sd.size(); ++i) sd[i] += (r[i] - mean[i]) * (r[i] - mean[i]);
  for (double& v : sd) v = std::sqrt(v / (runs.size() - 1));
  return sd;
}

// Lagrange weights of the quadratic through (x0, xa, xb) evaluated at x.
std::array<double, 3> Lagrange(double x0, double xa, double xb, double x) {
  return {(x - xa) * (x - xb) / ((x0 - xa) * (x0 - xb)),
          (x - x0) * (x - xb) / ((xa - x0) * (xa - xb)),
          (x - x0) * (x - xa) / ((xb - x0) * (xb - xa))};
}

// A run point added by the sequential design: parameters, mean of `runs` seeds per row (NaN for
// rows of conditions it did not run).
struct RunPoint {
  std::vector<double> p;
  Predictions mean;
  int runs = 0;
};

struct Surrogate {
  std::vector<double> p0, lo, hi;               // baseline and fit hull per parameter
  std::vector<std::array<double, 2>> design;    // two design points per parameter
  std::vector<std::array<Predictions, 2>> y;    // design means
  Predictions y0, seed_sd;
  int baseline_runs = 0, design_runs = 0;
  // Discrepancy correction (a Gaussian process on the quadratic's misses at the run points,
  // squared-exponential in hull-normalised parameters, noise s²/runs, amplitude per row the
  // mean squared miss): it passes through the verified runs and, away from them, adds the
  // misses seen so far to the variance, so surrogate error enters σ_p and the ranking.
  std::vector<RunPoint> points;
  std::vector<Eigen::MatrixXd> inverse;  // per row: (A K + N)^-1 over its points
  std::vector<Eigen::VectorXd> alpha;    // per row: (A K + N)^-1 r
  std::vector<std::vector<int>> used;    // per row: indices of points that ran it
  Predictions amplitude2;

  void Quadratic(const std::vector<double>& p, Predictions* mean, Predictions* variance) const {
    const size_t n = y0.size();
    mean->assign(n, 0.0);
    variance->assign(n, 0.0);
    double c0 = 1.0;
    std::vector<std::array<double, 3>> w(p.size());
    for (size_t j = 0; j < p.size(); ++j) {
      w[j] = Lagrange(p0[j], design[j][0], design[j][1], p[j]);
      c0 -= 1.0 - w[j][0];
    }
    for (size_t i = 0; i < n; ++i) {
      double m = c0 * y0[i];
      double v = c0 * c0 / baseline_runs;
      for (size_t j = 0; j < p.size(); ++j) {
        m += w[j][1] * y[j][0][i] + w[j][2] * y[j][1][i];
        v += (w[j][1] * w[j][1] + w[j][2] * w[j][2]) / design_runs;
      }
      (*mean)[i] = m;
      (*variance)[i] = v * seed_sd[i] * seed_sd[i];
    }
  }

  double Correlation(const std::vector<double>& a, const std::vector<double>& b) const {
    double d2 = 0.0;
    for (size_t j = 0; j < a.size(); ++j) {
      const double width = hi[j] > lo[j] ? hi[j] - lo[j] : 1.0;
      const double u = (a[j] - b[j]) / (kCorrectionLength * width);
      d2 += u * u;
    }
    return std::exp(-0.5 * d2);
  }

  void AddPoint(RunPoint point) {
    // The baseline is the first point, with no miss (the quadratic passes through it): without
    // it the correction learnt at a run point leaks to the baseline's own value, and a fit there
    // could claim a gap the baseline runs show (heap_c fitted mu_r = 0 with chi2 11 of 124).
    if (points.empty()) points.push_back(RunPoint{p0, y0, baseline_runs});
    points.push_back(std::move(point));
    const size_t n = y0.size();
    inverse.assign(n, {});
    alpha.assign(n, {});
    used.assign(n, {});
    amplitude2.assign(n, 0.0);
    std::vector<Predictions> quad(points.size());
    for (size_t a = 0; a < points.size(); ++a) {
      Predictions v;
      Quadratic(points[a].p, &quad[a], &v);
    }
    for (size_t i = 0; i < n; ++i) {
      std::vector<int>& u = used[i];
      for (size_t a = 0; a < points.size(); ++a)
        if (std::isfinite(points[a].mean[i])) u.push_back(static_cast<int>(a));
      if (u.empty()) continue;
      Eigen::VectorXd r(u.size());
      double sum2 = 0.0;
      for (size_t a = 0; a < u.size(); ++a) {
        r[a] = points[u[a]].mean[i] - quad[u[a]][i];
        sum2 += r[a] * r[a];
      }
      const double noise_floor = seed_sd[i] * seed_sd[i] / baseline_runs;
      // The baseline (point 0) is not a miss.
      const size_t misses = u.size() > 1 && u[0] == 0 ? u.size() - 1 : u.size();
      amplitude2[i] = std::max(sum2 / misses, noise_floor);
      Eigen::MatrixXd k(u.size(), u.size());
      for (size_t a = 0; a < u.size(); ++a)
        for (size_t b = 0; b < u.size(); ++b)
          k(a, b) = amplitude2[i] * Correlation(points[u[a]].p, points[u[b]].p) +
                    (a == b ? std::max(seed_sd[i] * seed_sd[i], 1e-30) / points[u[a]].runs : 0.0);
      inverse[i] = k.inverse();
      alpha[i] = inverse[i] * r;
    }
  }

  // Prediction and its variance per row at parameters p.
  void Evaluate(const std::vector<double>& p, Predictions* mean, Predictions* variance) const {
    Quadratic(p, mean, variance);
    if (points.empty()) return;
    std::vector<double> corr(points.size());
    for (size_t a = 0; a < points.size(); ++a) corr[a] = Correlation(p, points[a].p);
    for (size_t i = 0; i < y0.size(); ++i) {
      const std::vector<int>& u = used[i];
      if (u.empty()) continue;
      Eigen::VectorXd kv(u.size());
      for (size_t a = 0; a < u.size(); ++a) kv[a] = amplitude2[i] * corr[u[a]];
      (*mean)[i] += kv.dot(alpha[i]);
      (*variance)[i] += std::max(0.0, amplitude2[i] - kv.dot(inverse[i] * kv));
    }
  }
};

struct Scored {
  double chi_squared = 0.0;
  Predictions mean, variance;
};

proto::SplitSummary Summarise(const std::vector<Measurement>& rows, Split split,
                              const Predictions& mean, const Predictions& variance) {
  proto::SplitSummary s;
  double chi = 0.0;
  int n = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].split != split) continue;
    const double z = (mean[i] - rows[i].value) /
                     std::sqrt(rows[i].uncertainty * rows[i].uncertainty + variance[i]);
    chi += z * z;
    ++n;
  }
  s.set_points(n);
  s.set_chi_squared(chi);
  s.set_chi_squared_per_dof(n > 0 ? chi / n : 0.0);
  s.set_rms_standardised(n > 0 ? std::sqrt(chi / n) : 0.0);
  return s;
}

// Bounded minimisation of f over the box [lo, hi].
std::vector<double> Minimise(const std::function<double(const std::vector<double>&)>& f,
                             const std::vector<double>& lo, const std::vector<double>& hi) {
  const size_t k = lo.size();
  std::vector<double> best(k), trial(k);
  double best_value = 1e300;
  if (k == 1) {
    for (int g = 0; g < kGridPointsOneParameter; ++g) {
      trial[0] = lo[0] + (hi[0] - lo[0]) * g / (kGridPointsOneParameter - 1);
      const double v = f(trial);
      if (v < best_value) best_value = v, best = trial;
    }
  } else {
    const int axis_points = k <= 3 ? kGridPointsPerAxis : 1;
    std::vector<int> index(k, 0);
    for (bool done = false; !done;) {
      for (size_t j = 0; j < k; ++j)
        trial[j] = axis_points == 1 ? 0.5 * (lo[j] + hi[j])
                                    : lo[j] + (hi[j] - lo[j]) * index[j] / (axis_points - 1);
      const double v = f(trial);
      if (v < best_value) best_value = v, best = trial;
      size_t j = 0;
      while (j < k && ++index[j] >= axis_points) index[j++] = 0;
      done = j == k;
    }
  }
  // Coordinate-wise golden-section refinement in shrinking windows around the best point.
  double window = k == 1 ? 2.0 / (kGridPointsOneParameter - 1) : 2.0 / (kGridPointsPerAxis - 1);
  for (int round = 0; round < kRefineRounds; ++round, window *= 0.25) {
    for (size_t j = 0; j < k; ++j) {
      double a = std::max(lo[j], best[j] - window * (hi[j] - lo[j]));
      double b = std::min(hi[j], best[j] + window * (hi[j] - lo[j]));
      const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
      trial = best;
      for (int it = 0; it < 40; ++it) {
        const double c = b - ratio * (b - a), d = a + ratio * (b - a);
        trial[j] = c;
        const double fc = f(trial);
        trial[j] = d;
        const double fd = f(trial);
        if (fc < fd) b = d; else a = c;
      }
      trial[j] = 0.5 * (a + b);
      const double v = f(trial);
      if (v < best_value) best_value = v, best = trial;
    }
  }
  return best;
}

std::string FormatValues(const std::vector<std::string>& names, const std::vector<double>& v,
                         const std::vector<double>& sigma) {
  std::vector<std::string> parts;
  for (size_t j = 0; j < v.size(); ++j)
    parts.push_back(absl::StrFormat("%s = %.4g ± %.2g", names[j], v[j], sigma[j]));
  return absl::StrJoin(parts, ", ");
}

// Fits `sur` on the calibration split and fills the fit fields of `c` (parameters, σ from the
// Δχ² = 1 profile, χ², AIC, BIC, p, pattern cosine, bound flags). Returns whether any parameter
// sits at a bound.
bool FitCandidate(const std::vector<Measurement>& rows, const Surrogate& sur, const Predictions& y0,
                  const Predictions& sigma_total, double chi0, int n_cal,
                  proto::CandidateResult* c) {
  const int n_rows = static_cast<int>(rows.size());
  const size_t k = sur.p0.size();
  auto chi_of = [&](const std::vector<double>& p, Scored* scored) {
    Scored local;
    Scored& s = scored ? *scored : local;
    sur.Evaluate(p, &s.mean, &s.variance);
    double chi = 0.0;
    for (int i = 0; i < n_rows; ++i) {
      if (rows[i].split != Split::kCalibration) continue;
      const double d = s.mean[i] - rows[i].value;
      chi += d * d / (rows[i].uncertainty * rows[i].uncertainty + s.variance[i]);
    }
    s.chi_squared = chi;
    return chi;
  };
  const auto f = [&](const std::vector<double>& p) { return chi_of(p, nullptr); };
  const std::vector<double> best = Minimise(f, sur.lo, sur.hi);
  Scored scored;
  const double chi = chi_of(best, &scored);
  c->clear_parameters();
  c->clear_parameter_sigmas();
  c->clear_at_bound();
  bool any_bound = false;
  for (size_t j = 0; j < k; ++j) {
    // Δχ² = 1 profile along parameter j, the others at the optimum.
    std::vector<double> trial = best;
    double low = best[j], high = best[j];
    const int steps = kGridPointsOneParameter;
    const double step = (sur.hi[j] - sur.lo[j]) / (steps - 1);
    for (trial[j] = best[j]; trial[j] >= sur.lo[j] && f(trial) <= chi + 1.0; trial[j] -= step) low = trial[j];
    trial = best;
    for (trial[j] = best[j]; trial[j] <= sur.hi[j] && f(trial) <= chi + 1.0; trial[j] += step) high = trial[j];
    const bool at_bound = best[j] - sur.lo[j] < kBoundFraction * (sur.hi[j] - sur.lo[j]) ||
                          sur.hi[j] - best[j] < kBoundFraction * (sur.hi[j] - sur.lo[j]);
    any_bound |= at_bound;
    c->add_parameters(best[j]);
    c->add_parameter_sigmas(std::max(0.5 * (high - low), 0.5 * step));
    c->add_at_bound(at_bound);
  }
  c->set_chi_squared(chi);
  c->set_chi_squared_reduction(chi0 - chi);
  c->set_aic(chi + 2.0 * k);
  c->set_bic(chi + k * std::log(static_cast<double>(n_cal)));
  c->set_p_value(analysis::ChiSquaredSurvival(chi, std::max<double>(1, n_cal - static_cast<int>(k))));
  double rr = 0, ss = 0, rs = 0;
  for (int i = 0; i < n_rows; ++i) {
    if (rows[i].split != Split::kCalibration) continue;
    const double r = (rows[i].value - y0[i]) / sigma_total[i];
    const double s = (scored.mean[i] - y0[i]) / sigma_total[i];
    rr += r * r, ss += s * s, rs += r * s;
  }
  c->set_pattern_cosine(rr > 0 && ss > 0 ? rs / std::sqrt(rr * ss) : 0.0);
  return any_bound;
}

}  // namespace

absl::StatusOr<proto::DiagnosisResult> Diagnose(const MeasurementSet& measurements,
                                                Simulator& simulator,
                                                const DiagnosisOptions& options) {
  const Model& model = simulator.model();
  const std::vector<Measurement>& rows = measurements.rows;
  const int n_rows = static_cast<int>(rows.size());
  std::map<std::string, ConditionRows> by_condition;
  for (int i = 0; i < n_rows; ++i) {
    if (model.conditions.count(rows[i].condition) == 0) {
      std::vector<std::string> labels;
      for (const auto& [l, s] : model.conditions) labels.push_back(l);
      return absl::InvalidArgumentError(absl::StrCat(
          "measurement row ", i + 1, ": condition '", rows[i].condition, "' is not in the model (",
          absl::StrJoin(labels, ", "), ")"));
    }
    ConditionRows& group = by_condition[rows[i].condition];
    group.rows.push_back(i);
    group.requests.push_back({rows[i].observable, rows[i].has_coordinate, rows[i].coordinate});
  }
  int n_cal = 0;
  for (const Measurement& m : rows) n_cal += m.split == Split::kCalibration;
  if (n_cal == 0) return absl::InvalidArgumentError("no calibration rows");

  proto::DiagnosisResult result;
  result.set_model(model.path);

  // (1) WHERE.
  const int K = model.baseline_seeds;
  auto baseline_runs = RunSeeds(simulator, by_condition, n_rows, {}, model.first_seed, K);
  if (!baseline_runs.ok()) return baseline_runs.status();
  const Predictions y0 = Mean(*baseline_runs);
  const Predictions seed_sd = SampleSd(*baseline_runs, y0);
  Predictions var0(n_rows);
  for (int i = 0; i < n_rows; ++i) var0[i] = seed_sd[i] * seed_sd[i] / K;
  Predictions sigma_total(n_rows);
  for (int i = 0; i < n_rows; ++i) {
    const Measurement& m = rows[i];
    sigma_total[i] = std::sqrt(m.uncertainty * m.uncertainty + var0[i]);
    proto::ResidualRow* r = result.add_residuals();
    r->set_observable(m.observable);
    r->set_condition(m.condition);
    r->set_has_coordinate(m.has_coordinate);
    r->set_coordinate(m.coordinate);
    r->set_split(SplitName(m.split));
    r->set_measured(m.value);
    r->set_measured_sigma(m.uncertainty);
    r->set_simulated(y0[i]);
    r->set_simulated_sigma(std::sqrt(var0[i]));
    r->set_seed_sd(seed_sd[i]);
    r->set_standardised((y0[i] - m.value) / sigma_total[i]);
    r->set_significant(std::abs(r->standardised()) > options.significance_z);
  }
  *result.mutable_calibration_before() = Summarise(rows, Split::kCalibration, y0, var0);
  const double chi0 = result.calibration_before().chi_squared();
  result.set_calibration_p_value(analysis::ChiSquaredSurvival(chi0, n_cal));
  const bool gap = result.calibration_p_value() < options.alpha;

  // (2) WHICH.
  std::map<std::string, ConditionRows> calibration_conditions;
  for (const auto& [label, group] : by_condition)
    for (int i : group.rows)
      if (rows[i].split == Split::kCalibration) calibration_conditions[label] = group;
  // The surrogate is fitted on the calibration rows only; with verification runs the validation
  // "after" comes from runs, so the design runs need only the calibration conditions.
  const std::map<std::string, ConditionRows>& design_conditions =
      options.verify ? calibration_conditions : by_condition;
  std::vector<const EffectDefinition*> effects;
  if (!options.only_effect.empty()) {
    const EffectDefinition* e = EffectRegistry::Global().Find(options.only_effect);
    if (e == nullptr) return absl::NotFoundError(absl::StrCat("unknown effect '", options.only_effect, "'"));
    effects.push_back(e);
  } else if (model.spec.effects_size() > 0) {
    for (const std::string& name : model.spec.effects()) {
      const EffectDefinition* e = EffectRegistry::Global().Find(name);
      if (e == nullptr) return absl::NotFoundError(absl::StrCat("model names unknown effect '", name, "'"));
      effects.push_back(e);
    }
  } else {
    effects = EffectRegistry::Global().All();
  }
  std::deque<EffectDefinition> searched;
  if (const absl::Status s = ApplySearchRanges(model.spec, &effects, &searched); !s.ok()) return s;
  const proto::Study& reference = model.conditions.begin()->second;
  std::map<std::string, Surrogate> surrogates;
  for (const EffectDefinition* effect : effects) {
    proto::CandidateResult* c = result.add_candidates();
    c->set_effect(effect->name);
    c->set_available(effect->available);
    for (const EffectParameter& p : effect->parameters) c->add_parameter_names(p.name);
    if (!effect->available) {
      c->set_note(absl::StrCat("unavailable: ", effect->unavailable_reason));
      continue;
    }
    bool applicable = true;
    for (const auto& [label, study] : model.conditions) {
      if (const absl::Status s = effect->applicable(study); !s.ok()) {
        c->set_note(absl::StrCat("not applicable to condition ", label, ": ", s.message()));
        applicable = false;
        break;
      }
    }
    c->set_applicable(applicable);
    if (!applicable) continue;
    auto baseline = effect->baseline(reference);
    if (!baseline.ok()) return baseline.status();
    Surrogate sur;
    sur.y0 = y0;
    sur.seed_sd = seed_sd;
    sur.baseline_runs = K;
    sur.design_runs = model.design_seeds;
    sur.p0 = *baseline;
    const size_t k = effect->parameters.size();
    sur.design.resize(k);
    sur.y.resize(k);
    for (size_t j = 0; j < k && applicable; ++j) {
      const EffectParameter& p = effect->parameters[j];
      const double p0 = sur.p0[j], width = p.prior_max - p.prior_min;
      const double mid = 0.5 * (p.prior_min + p.prior_max);
      if (p0 > p.prior_min + 0.1 * width && p0 < p.prior_max - 0.1 * width) {
        sur.design[j] = {p.prior_min, p.prior_max};
      } else if (p0 <= p.prior_min + 0.1 * width) {
        sur.design[j] = {mid, p.prior_max};
      } else {
        sur.design[j] = {mid, p.prior_min};
      }
      sur.lo.push_back(std::min(p0, p.prior_min));
      sur.hi.push_back(std::max(p0, p.prior_max));
      for (int d = 0; d < 2; ++d) {
        EffectSetting setting{effect, sur.p0};
        setting.values[j] = sur.design[j][d];
        auto runs = RunSeeds(simulator, design_conditions, n_rows, setting, model.first_seed,
                             model.design_seeds);
        if (!runs.ok()) {
          // A design point the engine cannot run (e.g. an overlap guard) drops the candidate,
          // not the diagnosis.
          c->set_applicable(false);
          c->set_note(absl::StrCat("design run failed: ", runs.status().message()));
          applicable = false;
          break;
        }
        sur.y[j][d] = Mean(*runs);
      }
    }
    if (!applicable) continue;
    // A fourth point per parameter, in the middle of the widest gap between the baseline and the
    // two design points, enters through the discrepancy correction: a response that bends
    // between the quadratic's nodes (rolling resistance rising steeply from 0, then levelling
    // off) is caught before any candidate is ranked, and its miss widens the surrogate's variance.
    for (size_t j = 0; j < k; ++j) {
      std::array<double, 3> nodes = {sur.p0[j], sur.design[j][0], sur.design[j][1]};
      std::sort(nodes.begin(), nodes.end());
      const double x = nodes[1] - nodes[0] >= nodes[2] - nodes[1] ? 0.5 * (nodes[0] + nodes[1])
                                                                  : 0.5 * (nodes[1] + nodes[2]);
      EffectSetting setting{effect, sur.p0};
      setting.values[j] = x;
      auto runs = RunSeeds(simulator, design_conditions, n_rows, setting, model.first_seed,
                           model.design_seeds);
      if (!runs.ok()) continue;  // e.g. an overlap guard: the quadratic alone
      RunPoint point{setting.values, Predictions(n_rows, std::nan("")), model.design_seeds};
      const Predictions mean = Mean(*runs);
      for (const auto& [label, group] : design_conditions)
        for (int i : group.rows) point.mean[i] = mean[i];
      sur.AddPoint(std::move(point));
    }
    FitCandidate(rows, sur, y0, sigma_total, chi0, n_cal, c);
    c->set_surrogate_chi_squared(c->chi_squared());
    surrogates[effect->name] = std::move(sur);
  }

  // Sequential design (trust-region model management): run the best candidates at their fitted
  // point, add the runs to their surrogates, refit; the verified χ² is that of the runs at the
  // best verified point, and a candidate whose own runs miss the data cannot be named.
  {
    std::vector<proto::CandidateResult*> order;
    // Every candidate that lowers χ² is eligible, not only those whose surrogate fit is already
    // consistent: a quadratic through three points can miss a strongly non-linear response (a
    // large base friction / damping change), and only runs at the fit tell a candidate that
    // cannot close the gap from a surrogate that cannot. Surrogate-consistent candidates first,
    // then by AIC.
    for (proto::CandidateResult& c : *result.mutable_candidates())
      if (c.available() && c.applicable() && c.chi_squared_reduction() > 0.0) order.push_back(&c);
    std::sort(order.begin(), order.end(), [&](const auto* a, const auto* b) {
      const bool ca = a->p_value() >= options.alpha, cb = b->p_value() >= options.alpha;
      if (ca != cb) return ca;
      return a->aic() < b->aic();
    });
    if (!gap) order.clear();  // nothing to explain: no refinement runs
    if (order.size() > static_cast<size_t>(kRefinedCandidates)) order.resize(kRefinedCandidates);
    for (proto::CandidateResult* c : order) {
      const EffectDefinition* effect = EffectRegistry::Global().Find(c->effect());
      Surrogate& sur = surrogates.at(c->effect());
      int runs_added = 0;
      for (int round = 0; round < kMaxRefinements; ++round) {
        const std::vector<double> at(c->parameters().begin(), c->parameters().end());
        auto runs = RunSeeds(simulator, calibration_conditions, n_rows, {effect, at},
                             model.first_seed, K);
        if (!runs.ok()) {
          c->set_note(absl::StrCat(c->note(), c->note().empty() ? "" : "; ",
                                   "refinement run failed: ", runs.status().message()));
          break;
        }
        runs_added += K;
        RunPoint point{at, Predictions(n_rows, std::nan("")), K};
        const Predictions mean = Mean(*runs);
        // Seed noise of the K-run mean as in the validation (3): the larger of the baseline's
        // and these runs' own scatter.
        const Predictions run_sd = SampleSd(*runs, mean);
        double verified = 0.0;
        for (const auto& [label, group] : calibration_conditions) {
          for (int i : group.rows) {
            point.mean[i] = mean[i];
            if (rows[i].split != Split::kCalibration) continue;
            const double d = mean[i] - rows[i].value;
            const double sd = std::max(seed_sd[i], run_sd[i]);
            verified += d * d / (rows[i].uncertainty * rows[i].uncertainty + sd * sd / K);
          }
        }
        // The incumbent is the best point the runs have verified (as in any trust-region or
        // surrogate-based optimisation, the reported solution is an evaluated point, not the
        // surrogate's optimum): where a parameter is nearly unidentifiable (μ_b under strong
        // damping) the fit wanders along the valley and the last point need not be the best.
        if (!c->verified() || verified < c->verified_chi_squared()) {
          c->set_verified(true);
          c->set_verified_chi_squared(verified);
          c->set_verified_p_value(analysis::ChiSquaredSurvival(
              verified, std::max<double>(1, n_cal - c->parameters_size())));
          c->clear_verified_parameters();
          for (double v : at) c->add_verified_parameters(v);
        }
        sur.AddPoint(std::move(point));
        FitCandidate(rows, sur, y0, sigma_total, chi0, n_cal, c);
        bool converged = true;
        for (int j = 0; j < c->parameters_size(); ++j) {
          const double width = sur.hi[j] - sur.lo[j];
          converged &= std::abs(c->parameters(j) - at[j]) <
                       std::max(kConvergedFraction * width, 0.5 * c->parameter_sigmas(j));
        }
        if (converged) break;
      }
      c->set_refinement_runs(runs_added);
      // Report the incumbent: the validation runs and the scorer see the verified point (the
      // Δχ² = 1 σ of the last surrogate fit is kept).
      if (c->verified()) {
        for (int j = 0; j < c->parameters_size(); ++j) {
          c->set_parameters(j, c->verified_parameters(j));
        }
      }
    }
  }
  // Notes, once the fits are final.
  for (proto::CandidateResult& c : *result.mutable_candidates()) {
    if (!c.available() || !c.applicable()) continue;
    std::vector<std::string> notes;
    if (!c.note().empty()) notes.push_back(c.note());
    bool any_bound = false;
    for (bool b : c.at_bound()) any_bound |= b;
    if (any_bound) notes.push_back("fit at a prior bound");
    if (c.p_value() < options.alpha) {
      notes.push_back(absl::StrFormat("cannot close the gap within its prior (chi2 = %.1f for %d points)",
                                      c.chi_squared(), n_cal));
    } else if (c.verified() && c.verified_p_value() < options.alpha) {
      notes.push_back(absl::StrFormat(
          "its own runs at the fit miss the data (verified chi2 = %.1f for %d points)",
          c.verified_chi_squared(), n_cal));
    }
    c.set_note(absl::StrJoin(notes, "; "));
  }

  // Rank: confirmed by their own runs first (by the runs' AIC), then the surrogate's AIC.
  std::vector<proto::CandidateResult*> ranked;
  for (proto::CandidateResult& c : *result.mutable_candidates())
    if (c.available() && c.applicable()) ranked.push_back(&c);
  // A candidate its own runs confirm ranks above any that is unverified or refuted (a candidate
  // that cannot close the gap inside its prior loses to one that can), then by AIC.
  const auto confirmed = [&](const proto::CandidateResult* c) {
    return c->p_value() >= options.alpha && c->verified() &&
           c->verified_p_value() >= options.alpha;
  };
  // Among confirmed candidates the runs' own χ² decides (vchi2 + 2k, an AIC of the runs at the
  // verified point): the surrogate's χ² is an interpolation, the runs are the model itself.
  const auto standing = [&](const proto::CandidateResult* c) {
    return gap && confirmed(c) ? c->verified_chi_squared() + 2.0 * c->parameters_size() : c->aic();
  };
  std::stable_sort(ranked.begin(), ranked.end(), [&](const auto* a, const auto* b) {
    if (gap && confirmed(a) != confirmed(b)) return confirmed(a);
    return standing(a) < standing(b);
  });
  for (size_t r = 0; r < ranked.size(); ++r) ranked[r]->set_rank(static_cast<int>(r + 1));

  std::vector<std::string> unreachable;
  for (const proto::CandidateResult* c : ranked)
    if (c->p_value() < options.alpha || (c->verified() && c->verified_p_value() < options.alpha))
      unreachable.push_back(c->effect());
  const proto::CandidateResult* best = ranked.empty() ? nullptr : ranked.front();
  if (!gap) {
    result.set_verdict(proto::DiagnosisResult::NO_SIGNIFICANT_GAP);
    result.set_verdict_text(absl::StrFormat(
        "no significant gap: calibration chi2 = %.1f for %d points (p = %.3g >= %.0e)", chi0, n_cal,
        result.calibration_p_value(), options.alpha));
  } else if (best != nullptr && confirmed(best) && best->aic() < chi0) {
    result.set_verdict(proto::DiagnosisResult::ONE_EFFECT);
    result.set_verdict_effect(best->effect());
    std::vector<std::string> names(best->parameter_names().begin(), best->parameter_names().end());
    std::vector<double> values(best->parameters().begin(), best->parameters().end());
    std::vector<double> sigmas(best->parameter_sigmas().begin(), best->parameter_sigmas().end());
    std::string text = absl::StrFormat(
        "one effect: %s (%s); calibration chi2 %.1f -> %.1f for %d points (baseline p = %.2g)",
        best->effect(), FormatValues(names, values, sigmas), chi0, best->chi_squared(), n_cal,
        result.calibration_p_value());
    if (ranked.size() > 1 && confirmed(ranked[1]) &&
        standing(ranked[1]) - standing(best) < kAmbiguousDeltaAic) {
      const double delta = standing(ranked[1]) - standing(best);
      absl::StrAppend(&text, absl::StrFormat("; runner-up %s within dAIC = %.1f (not distinguished "
                                             "by these data)",
                                             ranked[1]->effect(), delta));
    }
    if (!unreachable.empty()) {
      absl::StrAppend(&text, "; cannot reach the data within their priors: ",
                      absl::StrJoin(unreachable, ", "));
    }
    result.set_verdict_text(text);
  } else {
    result.set_verdict(proto::DiagnosisResult::NOT_EXPLAINED);
    result.set_verdict_text(absl::StrFormat(
        "gap not explained by any candidate: calibration chi2 = %.1f for %d points (p = %.2g); "
        "best %s leaves chi2 = %.1f (p = %.2g)",
        chi0, n_cal, result.calibration_p_value(), best ? best->effect() : "-",
        best ? best->chi_squared() : chi0, best ? best->p_value() : 0.0));
  }

  // (3) HOW FAR.
  *result.mutable_validation_before() = Summarise(rows, Split::kValidation, y0, var0);
  const int n_val = result.validation_before().points();
  if (n_val > 0 && best != nullptr && result.verdict() != proto::DiagnosisResult::NO_SIGNIFICANT_GAP) {
    const EffectDefinition* effect = EffectRegistry::Global().Find(best->effect());
    const std::vector<double> fitted(best->parameters().begin(), best->parameters().end());
    Predictions mean, variance;
    if (options.verify) {
      auto runs = RunSeeds(simulator, by_condition, n_rows, {effect, fitted}, model.first_seed, K);
      if (!runs.ok()) return runs.status();
      mean = Mean(*runs);
      // Seed noise of a K-run mean: the larger of the baseline's and the verification runs' own
      // scatter (a row with no baseline scatter, e.g. bare floor, may scatter at the fit).
      const Predictions verify_sd = SampleSd(*runs, mean);
      variance.resize(n_rows);
      for (int i = 0; i < n_rows; ++i)
        variance[i] = std::max(seed_sd[i], verify_sd[i]) * std::max(seed_sd[i], verify_sd[i]) / K;
      result.set_validation_from_runs(true);
    } else {
      surrogates.at(best->effect()).Evaluate(fitted, &mean, &variance);
    }
    *result.mutable_validation_after() = Summarise(rows, Split::kValidation, mean, variance);
  } else {
    *result.mutable_validation_after() = result.validation_before();
  }
  const double before = result.validation_before().chi_squared();
  const double after = result.validation_after().chi_squared();
  result.set_validation_chi_squared_ratio(before > 0 ? after / before : 1.0);
  const double excess = before - n_val;
  result.set_validation_shrink(excess > 0 ? 1.0 - std::max(after - n_val, 0.0) / excess : 0.0);
  *result.mutable_cost() = simulator.cost();
  return result;
}

}  // namespace granular::sim2real
