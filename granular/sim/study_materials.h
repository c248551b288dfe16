// study_materials.h -- reading a study config's materials: which materials the free and the
// glued particle sources use, and the contact coefficients of a material pair (the listed pair
// in either order, else contact.default_pair, as build_system.cc resolves them).
// Studies that edit a config (sim2real's candidate effects) and post-processors that report a
// run's parameters (drum_sweep's wall friction) read pairs through one rule.
#ifndef GRANULAR_SIM_STUDY_MATERIALS_H_
#define GRANULAR_SIM_STUDY_MATERIALS_H_

#include <string>
#include <vector>

#include "proto/study.pb.h"

namespace granular {

// Sorted, without repeats: materials of sources that are not glued layers (lattice, data file).
std::vector<std::string> FreeParticleMaterials(const proto::Study& study);
// Sorted, without repeats: materials of glued-layer sources.
std::vector<std::string> GluedParticleMaterials(const proto::Study& study);

// The coefficients of the pair (a, b) as listed in either order, else default_pair: what the
// engine uses (study_config refuses a pair listed twice, so there is one listing to find).
const proto::PairCoefficients& MaterialPairCoefficients(const proto::Study& study,
                                                         const std::string& a,
                                                         const std::string& b);
// The listed pair (a, b), added as a copy of default_pair when not listed, so editing it
// changes that pair alone.
proto::PairCoefficients* MutableMaterialPairCoefficients(proto::Study* study,
                                                         const std::string& a,
                                                         const std::string& b);

}  // namespace granular

#endif  // GRANULAR_SIM_STUDY_MATERIALS_H_
