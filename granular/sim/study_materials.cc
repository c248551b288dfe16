#include "granular/sim/study_materials.h"

#include <set>

namespace granular {
namespace {

std::vector<std::string> SourceMaterials(const proto::Study& study, bool glued) {
  std::set<std::string> names;
  for (const proto::ParticleSource& source : study.particles()) {
    if (source.has_glued_layer() == glued) names.insert(source.material());
  }
  return {names.begin(), names.end()};
}

bool IsPair(const proto::MaterialPair& pair, const std::string& a, const std::string& b) {
  return (pair.first() == a && pair.second() == b) || (pair.first() == b && pair.second() == a);
}

}  // namespace

std::vector<std::string> FreeParticleMaterials(const proto::Study& study) {
  return SourceMaterials(study, /*glued=*/false);
}

std::vector<std::string> GluedParticleMaterials(const proto::Study& study) {
  return SourceMaterials(study, /*glued=*/true);
}

const proto::PairCoefficients& MaterialPairCoefficients(const proto::Study& study,
                                                         const std::string& a,
                                                         const std::string& b) {
  for (const proto::MaterialPair& pair : study.contact().pairs()) {
    if (IsPair(pair, a, b)) return pair.coefficients();
  }
  return study.contact().default_pair();
}

proto::PairCoefficients* MutableMaterialPairCoefficients(proto::Study* study,
                                                         const std::string& a,
                                                         const std::string& b) {
  proto::ContactLaw* law = study->mutable_contact();
  for (proto::MaterialPair& pair : *law->mutable_pairs()) {
    if (IsPair(pair, a, b)) return pair.mutable_coefficients();
  }
  proto::MaterialPair* pair = law->add_pairs();
  pair->set_first(a);
  pair->set_second(b);
  *pair->mutable_coefficients() = law->default_pair();
  return pair->mutable_coefficients();
}

}  // namespace granular
