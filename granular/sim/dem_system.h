// dem_system.h -- the DEM stepping loop for spheres (3D) and disks (2D): neighbour lists,
// pair and wall contacts, integration, guards. SI units.
//
// Determinism: each pair's force is computed once; forces are summed in an order fixed by the
// neighbour list and a constant block size (ComputeForces), never by the thread count, so 1, 2
// or 4 threads give the same bits.
#ifndef GRANULAR_SIM_DEM_SYSTEM_H_
#define GRANULAR_SIM_DEM_SYSTEM_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "granular/boundary/wall.h"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/pair_parameters.h"
#include "granular/io/snapshot.h"
#include "granular/neighbor/periodic_box.h"
#include "granular/neighbor/verlet_list.h"
#include "granular/sim/particles.h"

namespace granular {

enum class IntegratorScheme { kVelocityVerlet, kCenteredDamped };

struct SystemSettings {
  int dimension = 3;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // [m/s^2]
  PeriodicBox box;
  double time_step = 0.0;        // [s]
  double neighbor_skin = 0.0;    // [m]
  IntegratorScheme scheme = IntegratorScheme::kVelocityVerlet;
  double global_damping = 0.0;   // xi [1/s], centered-damped scheme only
  double max_overlap_fraction = 0.2;
  double max_distance_outside_domain = 0.0;  // [m]
  int threads = 0;               // 0 = OpenMP default
};

// Coefficients per (material, material) pair; symmetric.
class PairTable {
 public:
  explicit PairTable(int material_count = 0)
      : material_count_(material_count), table_(material_count * material_count) {}
  void Set(int a, int b, const PairParameters& params) {
    table_[a * material_count_ + b] = params.WithCachedDamping();
    table_[b * material_count_ + a] = params.WithCachedDamping();
  }
  const PairParameters& Get(int a, int b) const { return table_[a * material_count_ + b]; }
  int material_count() const { return material_count_; }

 private:
  int material_count_;
  std::vector<PairParameters> table_;
};

struct WallEntry {
  std::string name;
  Wall geometry;
  int32_t material = 0;
  bool rolling_friction = false;
  double remove_at_time = 0.0;  // 0 = never
  bool active = true;
};

// Everything needed to continue a run bit-for-bit (see checkpoint.h).
struct SystemState {
  int64_t step = 0;
  double time = 0.0;
  Particles particles;
  std::vector<uint8_t> wall_active;
  // Histories of touching pairs keyed by (smaller id, larger id), oriented smaller-id-first.
  std::vector<std::pair<std::pair<int64_t, int64_t>, ContactHistory>> pair_histories;
  std::vector<ContactHistory> wall_histories;  // particle-major, walls minor
};

class DemSystem {
 public:
  // Rows of the force loop are processed in blocks of this many particles (see ComputeForces);
  // a constant, so the floating-point association order never depends on the thread count.
  static constexpr int32_t kForceBlockSize = 2048;

  DemSystem(const SystemSettings& settings, Particles particles, std::vector<WallEntry> walls,
            PairTable pairs);

  // Builds the neighbour list and the forces of the initial state.
  void Initialize();
  // Restores a saved state (instead of Initialize).
  void Restore(const SystemState& state);
  SystemState Save() const;

  // One step of the configured integrator. `force_rebuild` rebuilds the neighbour list in this
  // step (used at checkpoint steps, so a restart rebuilds from the same configuration). Returns
  // an error naming the step, particle and quantity when a guard trips.
  absl::Status Step(bool force_rebuild = false);

  Snapshot MakeSnapshot(bool with_contacts) const;

  // Takes wall `w` out of the simulation from now on (the column-collapse tube is lifted).
  void RemoveWall(int w) { walls_[w].active = false; }

  double time() const { return time_; }
  int64_t step_count() const { return step_; }
  const Particles& particles() const { return particles_; }
  const SystemSettings& settings() const { return settings_; }
  const std::vector<WallEntry>& walls() const { return walls_; }
  int64_t rebuild_count() const { return rebuild_count_; }

  // Observables for time series.
  int32_t free_particle_count() const;
  double KineticEnergy() const;           // translational + rotational, free particles [J]
  double PotentialEnergy() const;         // -m g . x, free particles [J]
  double ElasticEnergy() const;           // normal springs 1/2 k_n delta^2 [J]
  Eigen::Vector3d CenterOfMass() const;   // free particles [m]
  int64_t ContactCount() const;           // particle-particle contacts touching now
  double MaxSpeed() const;                // [m/s]
  // Total force the particles exert on wall `w` [N].
  Eigen::Vector3d WallForce(int w) const;

 private:
  // Moves fixed particles along their walls' prescribed motion; true if one moved more than
  // half the skin since the last neighbour-list build.
  bool ApplyPrescribedMotion();
  void Rebuild(const absl::flat_hash_map<std::pair<int64_t, int64_t>, ContactHistory>*
                   saved_histories);
  // Evaluates all forces; with `closing_half_kick` > 0 also applies velocity Verlet's closing
  // half kick in the same pass and records the first particle breaking a guard.
  void ComputeForces(double closing_half_kick);
  // Opening half kick (or the damped update, eq. 2.13-2.14) and drift (eq. 2.15) in one pass;
  // true if a particle moved more than half the skin since the last build.
  bool AdvanceFreeParticles();
  void UpdateWalls();
  absl::Status CheckGuards() const;
  absl::flat_hash_map<std::pair<int64_t, int64_t>, ContactHistory> CollectPairHistories() const;

  SystemSettings settings_;
  Particles particles_;
  std::vector<WallEntry> walls_;
  PairTable pairs_;
  VerletList list_;
  std::vector<uint8_t> pairable_;

  // Per-pair slots (see the determinism note above).
  std::vector<ContactHistory> pair_history_;
  std::vector<Eigen::Vector3d> pair_force_;          // on first member (touching pairs)
  std::vector<Eigen::Vector3d> pair_torque_second_;  // crossing pairs only (ComputeForces)
  // Pairs whose first member lies in an earlier force block than the second, grouped by the
  // second member in increasing pair order (CSR), built with the neighbour list.
  std::vector<int64_t> crossing_offsets_;
  std::vector<int64_t> crossing_pairs_;
  std::vector<uint8_t> pair_touching_;
  // Particle-wall contacts, dense: index i * walls + w.
  std::vector<ContactHistory> wall_history_;
  std::vector<Eigen::Vector3d> wall_force_;

  double time_ = 0.0;
  int64_t step_ = 0;
  int64_t rebuild_count_ = 0;
  // Largest overlap / min radius seen in the last force evaluation, and where.
  double worst_overlap_ratio_ = 0.0;
  int64_t worst_overlap_pair_ = -1;
  // Lowest index of a free particle with a non-finite state / outside the domain, or n.
  int32_t first_non_finite_ = INT32_MAX;
  int32_t first_outside_ = INT32_MAX;
};

}  // namespace granular

#endif  // GRANULAR_SIM_DEM_SYSTEM_H_
