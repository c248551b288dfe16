#include "studies/sim2real/effects.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "absl/strings/str_cat.h"

namespace granular::sim2real {

absl::Status ApplySearchRanges(const proto::Sim2RealModel& model,
                               std::vector<const EffectDefinition*>* candidates,
                               std::deque<EffectDefinition>* searched) {
  for (const proto::Sim2RealModel::SearchRange& range : model.search_ranges()) {
    const std::string where = absl::StrCat("model search_ranges: effect '", range.effect(),
                                           "' parameter '", range.parameter(), "'");
    if (!(range.min() < range.max())) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": min ", range.min(),
                                                     " must be below max ", range.max()));
    }
    auto it = std::find_if(candidates->begin(), candidates->end(),
                           [&](const EffectDefinition* e) { return e->name == range.effect(); });
    if (it == candidates->end()) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": not among the candidates"));
    }
    EffectDefinition copy = **it;
    bool found = false;
    for (EffectParameter& p : copy.parameters) {
      if (p.name != range.parameter()) continue;
      found = true;
      p.present_min = p.PresentMin();
      p.present_max = p.PresentMax();
      p.prior_min = range.min();
      p.prior_max = range.max();
    }
    if (!found) return absl::InvalidArgumentError(absl::StrCat(where, ": no such parameter"));
    searched->push_back(std::move(copy));
    *it = &searched->back();
  }
  return absl::OkStatus();
}

proto::EffectDeclaration EffectDefinition::Declaration() const {
  proto::EffectDeclaration out;
  out.set_name(name);
  out.set_description(description);
  out.set_available(available);
  out.set_unavailable_reason(unavailable_reason);
  for (const EffectParameter& p : parameters) {
    proto::EffectParameterDeclaration* d = out.add_parameters();
    d->set_name(p.name);
    d->set_unit(p.unit);
    d->set_prior_min(p.prior_min);
    d->set_prior_max(p.prior_max);
    for (const std::string& f : p.config_fields) d->add_config_fields(f);
  }
  return out;
}

EffectRegistry& EffectRegistry::Global() {
  static EffectRegistry* registry = new EffectRegistry;
  return *registry;
}

absl::Status EffectRegistry::Register(EffectDefinition effect) {
  if (effect.name.empty()) return absl::InvalidArgumentError("effect: empty name");
  if (effects_.count(effect.name) > 0) {
    return absl::AlreadyExistsError(absl::StrCat("effect '", effect.name, "' registered twice"));
  }
  if (effect.parameters.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("effect '", effect.name, "': no parameters"));
  }
  for (const EffectParameter& p : effect.parameters) {
    if (!(p.prior_max > p.prior_min)) {
      return absl::InvalidArgumentError(absl::StrCat("effect '", effect.name, "' parameter '",
                                                     p.name, "': prior [", p.prior_min, ", ",
                                                     p.prior_max, "] is empty"));
    }
  }
  if (effect.available && (!effect.baseline || !effect.applicable || !effect.apply)) {
    return absl::InvalidArgumentError(
        absl::StrCat("effect '", effect.name, "': available but baseline/applicable/apply unset"));
  }
  const std::string name = effect.name;
  effects_.emplace(name, std::move(effect));
  return absl::OkStatus();
}

const EffectDefinition* EffectRegistry::Find(const std::string& name) const {
  const auto it = effects_.find(name);
  return it == effects_.end() ? nullptr : &it->second;
}

std::vector<const EffectDefinition*> EffectRegistry::All() const {
  std::vector<const EffectDefinition*> out;
  for (const auto& [name, effect] : effects_) out.push_back(&effect);
  return out;
}

proto::EffectLibrary EffectRegistry::Library() const {
  proto::EffectLibrary library;
  for (const auto& [name, effect] : effects_) *library.add_effects() = effect.Declaration();
  return library;
}

EffectRegistrar::EffectRegistrar(EffectDefinition effect) {
  const std::string name = effect.name;
  const absl::Status status = EffectRegistry::Global().Register(std::move(effect));
  if (!status.ok()) {
    std::fprintf(stderr, "sim2real effect library: %s\n", status.ToString().c_str());
    std::abort();
  }
}

}  // namespace granular::sim2real
