#include "studies/sim2real/report.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "granular/io/atomic_file.h"

namespace granular::sim2real {

std::string FormatReport(const proto::DiagnosisResult& r) {
  std::string out;
  absl::StrAppend(&out, "== (1) WHERE: standardised residuals z = (sim - real) / sqrt(s_meas^2 + s_sim^2)\n");
  absl::StrAppend(&out, absl::StrFormat("%-26s %-14s %10s %-11s %12s %10s %12s %10s %10s %7s\n",
                                        "observable", "condition", "coord", "split", "measured",
                                        "s_meas", "simulated", "s_sim", "seed_sd", "z"));
  for (const proto::ResidualRow& row : r.residuals()) {
    absl::StrAppend(&out, absl::StrFormat(
        "%-26s %-14s %10s %-11s %12.5g %10.3g %12.5g %10.3g %10.3g %7.2f%s\n", row.observable(),
        row.condition(), row.has_coordinate() ? absl::StrFormat("%.4g", row.coordinate()) : "-",
        row.split(), row.measured(), row.measured_sigma(), row.simulated(), row.simulated_sigma(),
        row.seed_sd(), row.standardised(), row.significant() ? "  *" : ""));
  }
  std::vector<std::string> flagged;
  for (const proto::ResidualRow& row : r.residuals()) {
    if (!row.significant()) continue;
    flagged.push_back(absl::StrCat(row.observable(), "[", row.condition(),
                                   row.has_coordinate() ? absl::StrFormat("@%.4g", row.coordinate()) : "",
                                   "] ", row.standardised() > 0 ? "sim high" : "sim low"));
  }
  absl::StrAppend(&out, "significant (|z| > 3): ", flagged.empty() ? "none" : absl::StrJoin(flagged, "; "), "\n");
  absl::StrAppend(&out, absl::StrFormat("calibration: chi2 = %.2f for %d points, chi2/dof = %.2f, p = %.3g\n\n",
                                        r.calibration_before().chi_squared(),
                                        r.calibration_before().points(),
                                        r.calibration_before().chi_squared_per_dof(),
                                        r.calibration_p_value()));
  absl::StrAppend(&out, "== (2) WHICH effect (fitted on the calibration split; confirmed by their own runs first, by vchi2 + 2k, then AIC;\n"
                       "   vchi2 = chi2 of K runs at the best verified point, the parameters shown; '-' = not refined)\n");
  absl::StrAppend(&out, absl::StrFormat("%4s %-26s %-40s %9s %9s %9s %9s %7s %8s %9s  %s\n", "rank",
                                        "effect", "parameters", "chi2", "d_chi2", "AIC", "BIC",
                                        "cos", "p", "vchi2", "note"));
  absl::StrAppend(&out, absl::StrFormat("%4s %-26s %-40s %9.2f %9s %9.2f %9.2f %7s %8.2g\n", "-",
                                        "(baseline)", "-", r.calibration_before().chi_squared(), "-",
                                        r.calibration_before().chi_squared(),
                                        r.calibration_before().chi_squared(), "-", r.calibration_p_value()));
  std::vector<const proto::CandidateResult*> order;
  for (const auto& c : r.candidates()) if (c.rank() > 0) order.push_back(&c);
  std::sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->rank() < b->rank(); });
  for (const auto& c : r.candidates()) if (c.rank() == 0) order.push_back(&c);
  for (const proto::CandidateResult* c : order) {
    if (c->rank() == 0) {
      absl::StrAppend(&out, absl::StrFormat("%4s %-26s %s\n", "-", c->effect(), c->note()));
      continue;
    }
    std::vector<std::string> parts;
    for (int j = 0; j < c->parameters_size(); ++j)
      parts.push_back(absl::StrFormat("%s=%.4g±%.2g%s", c->parameter_names(j), c->parameters(j),
                                      c->parameter_sigmas(j), c->at_bound(j) ? "|" : ""));
    absl::StrAppend(&out, absl::StrFormat("%4d %-26s %-40s %9.2f %9.2f %9.2f %9.2f %7.3f %8.2g %9s  %s\n",
                                          c->rank(), c->effect(), absl::StrJoin(parts, " "),
                                          c->chi_squared(), c->chi_squared_reduction(), c->aic(),
                                          c->bic(), c->pattern_cosine(), c->p_value(),
                                          c->verified() ? absl::StrFormat("%.2f", c->verified_chi_squared()) : "-",
                                          c->note()));
  }
  absl::StrAppend(&out, "verdict: ", r.verdict_text(), "\n\n");
  absl::StrAppend(&out, "== (3) HOW FAR: validation split\n");
  const auto& b = r.validation_before();
  const auto& a = r.validation_after();
  if (b.points() == 0) {
    absl::StrAppend(&out, "no validation rows\n");
  } else {
    absl::StrAppend(&out, absl::StrFormat("before: chi2 = %.2f, chi2/dof = %.3f, rms z = %.3f (%d points)\n",
                                          b.chi_squared(), b.chi_squared_per_dof(), b.rms_standardised(), b.points()));
    absl::StrAppend(&out, absl::StrFormat("after : chi2 = %.2f, chi2/dof = %.3f, rms z = %.3f (%s)\n",
                                          a.chi_squared(), a.chi_squared_per_dof(), a.rms_standardised(),
                                          r.validation_from_runs() ? "verification runs" : "surrogate/baseline"));
    absl::StrAppend(&out, absl::StrFormat("ratio chi2_after/chi2_before = %.3f, excess-chi2 shrink = %.1f%%\n",
                                          r.validation_chi_squared_ratio(), 100.0 * r.validation_shrink()));
  }
  const auto& cost = r.cost();
  absl::StrAppend(&out, absl::StrFormat(
      "\ncost: %d runs simulated (%.3g particle-steps, %.1f s), %d from cache; %.3g particle-steps "
      "behind the result\n",
      cost.runs_simulated(), static_cast<double>(cost.particle_steps_simulated()), cost.wall_seconds(),
      cost.runs_from_cache(), static_cast<double>(cost.particle_steps_total())));
  return out;
}

std::string ResidualCsv(const proto::DiagnosisResult& r) {
  std::string out = "observable,condition,coordinate,split,measured,measured_sigma,simulated,simulated_sigma,standardised\n";
  for (const auto& row : r.residuals()) {
    absl::StrAppend(&out, absl::StrFormat("%s,%s,%s,%s,%.8g,%.6g,%.8g,%.6g,%.6g\n", row.observable(),
                                          row.condition(),
                                          row.has_coordinate() ? absl::StrFormat("%.8g", row.coordinate()) : "",
                                          row.split(), row.measured(), row.measured_sigma(),
                                          row.simulated(), row.simulated_sigma(), row.standardised()));
  }
  return out;
}

absl::Status WriteText(const std::string& path, const std::string& text) {
  return WriteFileAtomically(path, text);
}

}  // namespace granular::sim2real
