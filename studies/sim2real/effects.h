// effects.h -- the library of candidate model extensions a sim-to-real diagnosis tries.
//
// An effect is a declared change to a Study: named parameters with prior ranges, the config
// fields they set, and an Apply() that edits the Study in memory. Effects register themselves
// (SIM2REAL_REGISTER_EFFECT in any linked .cc, see effect_library.cc); the diagnosis iterates the
// registry and never names an effect, so adding one touches no diagnosis code.
#ifndef STUDIES_SIM2REAL_EFFECTS_H_
#define STUDIES_SIM2REAL_EFFECTS_H_

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "granular/sim/study_materials.h"
#include "proto/sim2real.pb.h"
#include "proto/study.pb.h"

namespace granular::sim2real {

struct EffectParameter {
  std::string name;
  std::string unit;
  // The range the diagnosis searches (design points and fit hull, with the baseline's value).
  double prior_min = 0.0;
  double prior_max = 0.0;
  std::vector<std::string> config_fields;
  // The range in which the effect counts as *present* (blind truths draw from it), where it is
  // narrower than the searched range: e.g. a re-calibrated mu_p above the baseline's 0.4, where
  // the piles' shape saturates (thesis App. C.1), is not a detectable change. NaN = the prior.
  double present_min = std::numeric_limits<double>::quiet_NaN();
  double present_max = std::numeric_limits<double>::quiet_NaN();
  double PresentMin() const { return std::isnan(present_min) ? prior_min : present_min; }
  double PresentMax() const { return std::isnan(present_max) ? prior_max : present_max; }
};

struct EffectDefinition {
  std::string name;
  std::string description;
  std::vector<EffectParameter> parameters;
  bool available = true;
  std::string unavailable_reason;
  // The parameters' values in an unmodified study (the baseline the model already has).
  std::function<absl::StatusOr<std::vector<double>>(const proto::Study&)> baseline;
  // OK if the effect can act on this study (e.g. side-wall friction needs standing side walls);
  // else a status whose message says why not.
  std::function<absl::Status(const proto::Study&)> applicable;
  // Sets the parameters' values in `study`.
  std::function<absl::Status(const std::vector<double>& values, proto::Study* study)> apply;

  proto::EffectDeclaration Declaration() const;
};

// A model's own search ranges (Sim2RealModel.search_ranges) applied to the candidates: each
// named parameter of a named candidate gets the model's range as its searched range, and keeps
// the library's as its present range. `candidates` then points into `searched` for the changed
// effects (a deque, so the pointers stay valid). Fails naming the range when its effect is not a
// candidate, its parameter does not exist, or min >= max.
absl::Status ApplySearchRanges(const proto::Sim2RealModel& model,
                               std::vector<const EffectDefinition*>* candidates,
                               std::deque<EffectDefinition>* searched);

class EffectRegistry {
 public:
  static EffectRegistry& Global();
  // Fails on a duplicate name, missing functions or an empty/inverted prior.
  absl::Status Register(EffectDefinition effect);
  const EffectDefinition* Find(const std::string& name) const;
  std::vector<const EffectDefinition*> All() const;  // by name
  proto::EffectLibrary Library() const;

 private:
  std::map<std::string, EffectDefinition> effects_;
};

// Registers at static-initialisation time; aborts the program on an invalid definition (a
// programming error in the library, found on the first start).
struct EffectRegistrar {
  explicit EffectRegistrar(EffectDefinition effect);
};

#define SIM2REAL_CONCAT_INNER(a, b) a##b
#define SIM2REAL_CONCAT(a, b) SIM2REAL_CONCAT_INNER(a, b)
#define SIM2REAL_REGISTER_EFFECT(definition_expression)                                      \
  static const ::granular::sim2real::EffectRegistrar SIM2REAL_CONCAT(effect_registrar_,      \
                                                                     __LINE__)(              \
      definition_expression)

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_EFFECTS_H_
