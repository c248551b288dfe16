// build_shapes.h -- the level-set half of BuildSystem: the study's shapes (proto/shapes.proto)
// built once into a shared ShapeTable, the LS contact rule, and LS bodies on a lattice.
#ifndef GRANULAR_SIM_BUILD_SHAPES_H_
#define GRANULAR_SIM_BUILD_SHAPES_H_

#include <cstdint>
#include <map>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "granular/common/rng.h"
#include "granular/sim/dem_system.h"
#include "granular/sim/particles.h"
#include "proto/study.pb.h"

namespace granular {

// Builds every `study.shapes[k]` (index k in the table); errors name the shape's field path.
absl::StatusOr<ShapeTable> BuildShapeTable(const proto::Study& study);

// Index of each shape by name.
std::map<std::string, int32_t> ShapeIndex(const proto::Study& study);

LevelSetContactSettings LevelSetContactFromStudy(const proto::Study& study);

// LS bodies of `shape` on the source's lattice: spacing = spacing_in_max_diameters ×
// sizes.max_diameter_m, which must be >= 2 × the shape's bounding radius (error otherwise);
// each body gets a uniformly random orientation (about z in 2D) and its jitter from `rng`.
// Mass and inertia from the level set at `density` (2D: per `thickness` [m]).
absl::Status AddLevelSetLattice(const proto::ParticleSource& source, const std::string& path,
                                int32_t shape_index, const LevelSetShape& shape,
                                int32_t material, double density, double thickness, Rng rng,
                                int64_t& next_id, Particles& particles);

}  // namespace granular

#endif  // GRANULAR_SIM_BUILD_SHAPES_H_
