// dem_system.h -- the DEM stepping loop for spheres (3D) and disks (2D) and for level-set
// (LS-DEM) bodies of arbitrary shape: neighbour lists, pair and wall contacts, integration,
// guards. SI units.
//
// LS bodies (Particles::shape >= 0) index a shared table of LevelSetShape; the broad phase uses
// their bounding radius, pairs and wall contacts involving them go through level_set_contacts.h
// (the same Hooke/Coulomb law per contact point), and their rotation is advanced in the same
// kick-drift-kick / centred-damped passes: 3D by the NO_SQUISH free rotor (rigid_body.h) between
// torque kicks on L_W, 2D about z like disks, with the orientation turned by Δt ω.
// Sphere-sphere pairs never enter that code (one predictable branch per touching candidate pair
// when LS bodies are present, none otherwise).
//
// Membranes (granular/boundary/membrane.h, thesis ch. 4) are optional sets of member spheres with
// bonds and a follower pressure, given by SetMembranes. Their loads come from a separate serial
// pass after the contact passes (AddMembraneLoads): added to the members' force and torque, with
// the velocity Verlet closing half kick for that share, in membrane, bond, triangle order. Members
// are found by id after each rebuild (the rebuild permutes particles). Membranes must not cross a
// periodic boundary (positions are used as stored, unwrapped).
//
// Determinism: each pair's force is computed once; forces are summed in an order fixed by the
// neighbour list and a constant block size (ComputeForces), never by the thread count, so 1, 2
// or 4 threads give the same bits.
#ifndef GRANULAR_SIM_DEM_SYSTEM_H_
#define GRANULAR_SIM_DEM_SYSTEM_H_

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "granular/boundary/membrane.h"
#include "granular/boundary/wall.h"
#include "granular/contact/hooke_batch.h"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/pair_parameters.h"
#include "granular/geometry/level_set_shape.h"
#include "granular/io/snapshot.h"
#include "granular/neighbor/periodic_box.h"
#include "granular/neighbor/verlet_list.h"
#include "granular/sim/level_set_contacts.h"
#include "granular/sim/particles.h"

namespace granular {

enum class IntegratorScheme { kVelocityVerlet, kCenteredDamped };

enum class PairKernel { kAuto, kScalar, kSse2, kAvx2, kAvx512 };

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
  // A free particle beyond that distance leaves the simulation (at the next step's neighbour
  // build) instead of stopping the run: a bead rolling off the plate (App. C.1).
  bool remove_particles_leaving_domain = false;
  int threads = 0;               // 0 = OpenMP default
  // LS-DEM contact rule (LS-LS pairs, LS-wall contacts); unused without LS bodies.
  LevelSetContactSettings level_set_contact;
  // Sphere-pair kernel: the batch kernel at the widest instruction set the CPU runs, or a
  // named one (falling back to the widest available), or the scalar kernel. All give the same
  // bits (hooke_batch.h); the choice only changes speed.
  PairKernel pair_kernel = PairKernel::kAuto;
};

// The shapes LS bodies refer to by Particles::shape; shared, never copied per particle.
using ShapeTable = std::shared_ptr<const std::vector<LevelSetShape>>;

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
  // Contact points of touching pairs with an LS body, keyed and oriented as pair_histories.
  std::vector<std::pair<std::pair<int64_t, int64_t>, std::vector<LevelSetContactRecord>>>
      level_set_pair_records;
  // LS bodies' wall contact points, particle-major, walls minor (empty without LS bodies).
  std::vector<std::vector<LevelSetContactRecord>> level_set_wall_records;
  // Bond shear springs Δs [m] per membrane, per bond (membrane.h); the pressure is a function of
  // `time`, so it needs no state.
  std::vector<std::vector<Eigen::Vector3d>> membrane_shear_displacements;
};

class DemSystem {
 public:
  // Rows of the force loop are processed in blocks of this many particles (see ComputeForces);
  // a constant, so the floating-point association order never depends on the thread count.
  static constexpr int32_t kForceBlockSize = 2048;
  // Systems with LS bodies use smaller blocks: a body pair costs ~100 sphere pairs (node loops),
  // so 100 bodies in one 2048-row block left every thread but one idle. Blocks of 4-50 rows
  // measured alike on 2 threads (100 bodies); 16 was best by a little. Also a constant, fixed by
  // the system's kind, never by the thread count.
  static constexpr int32_t kLevelSetForceBlockSize = 16;
  int32_t force_block_size() const {
    return has_level_set_ ? kLevelSetForceBlockSize : kForceBlockSize;
  }

  // `shapes` must hold every shape index used by `particles` (CHECK), with their dimension.
  DemSystem(const SystemSettings& settings, Particles particles, std::vector<WallEntry> walls,
            PairTable pairs, ShapeTable shapes = nullptr);

  // Builds the neighbour list and the forces of the initial state. 3D LS bodies take their
  // angular momentum from the particles' angular velocities here.
  void Initialize();
  // Membranes whose bond and pressure loads join every force evaluation. Call before Initialize
  // or Restore. Members must be spheres of this system (CHECK), in a 3D system; fixed members
  // keep their prescribed motion and drop their membrane loads.
  void SetMembranes(std::vector<Membrane> membranes);
  const std::vector<Membrane>& membranes() const { return membranes_; }
  // Pressure [Pa] membrane `m` applies now, and the volume it encloses [m³].
  double MembranePressure(int m) const { return membranes_[m].pressure.PressureAt(time_); }
  double MembraneVolume(int m) const;

  // Restores a saved state (instead of Initialize).
  void Restore(const SystemState& state);
  SystemState Save() const;

  // One step of the configured integrator. `force_rebuild` rebuilds the neighbour list in this
  // step (for a checkpoint that has waited a whole interval for a rebuild: a restart rebuilds
  // from the saved configuration, so checkpoints are taken on rebuild steps only). Returns
  // an error naming the step, particle and quantity when a guard trips.
  absl::Status Step(bool force_rebuild = false);

  Snapshot MakeSnapshot(bool with_contacts) const;

  // Takes wall `w` out of the simulation from now on (the column-collapse tube is lifted). The
  // beads glued on it go with it: the next step's neighbour rebuild drops them.
  void RemoveWall(int w);

  // Starts wall w's prescribed rotation / translation at `time`. A motion that starts with a
  // stage (PrescribedRotation.start_stage) is built waiting (start time +infinity), and the
  // study runner starts it when the stage starts; the wall has not moved until then.
  void StartWallRotation(int w, double time);
  void StartWallTranslation(int w, double time);

  double time() const { return time_; }
  int64_t step_count() const { return step_; }
  const Particles& particles() const { return particles_; }
  const SystemSettings& settings() const { return settings_; }
  const std::vector<WallEntry>& walls() const { return walls_; }
  const ShapeTable& shapes() const { return shapes_; }
  bool has_level_set_bodies() const { return has_level_set_; }
  // "scalar" or the batch kernel's instruction set ("sse2", "avx2", "avx512").
  const char* pair_kernel_name() const;
  // Switches the sphere-pair kernel (SystemSettings::pair_kernel); the results do not change.
  void SetPairKernel(PairKernel kernel) {
    settings_.pair_kernel = kernel;
    ChoosePairKernel();
  }
  // Angular momentum about the centres plus orbital momentum, free particles [kg m²/s].
  Eigen::Vector3d AngularMomentum() const;
  int64_t rebuild_count() const { return rebuild_count_; }
  // Free particles dropped for leaving the domain (SystemSettings::remove_particles_leaving_domain)
  // since construction or the last Restore.
  int64_t removed_particle_count() const { return removed_particle_count_; }
  // Fixed beads dropped with the wall they were glued on (RemoveWall, Wall.remove_at_time_s).
  int64_t removed_glued_count() const { return removed_glued_count_; }

  // Observables for time series.
  int32_t free_particle_count() const;
  double KineticEnergy() const;           // translational + rotational, free particles [J]
  double PotentialEnergy() const;         // -m g . x, free particles [J]
  double ElasticEnergy() const;           // normal springs 1/2 k_n delta^2 [J]
  Eigen::Vector3d CenterOfMass() const;   // free particles [m]
  int64_t ContactCount() const;           // particle-particle contacts touching now (pairs)
  double MaxSpeed() const;                // [m/s]
  // Total force the particles exert on wall `w` [N].
  Eigen::Vector3d WallForce(int w) const;

 private:
  // Moves fixed particles along their walls' prescribed motion; true if one moved more than
  // half the skin since the last neighbour-list build.
  bool ApplyPrescribedMotion();
  using HistoryMap = absl::flat_hash_map<std::pair<int64_t, int64_t>, ContactHistory>;
  using RecordMap =
      absl::flat_hash_map<std::pair<int64_t, int64_t>, std::vector<LevelSetContactRecord>>;
  // With `remove_leavers` free particles beyond the domain margin (the setting on) and beads
  // glued on a removed wall are dropped; Restore passes false so a restart rebuilds exactly like
  // the original run.
  void Rebuild(const HistoryMap* saved_histories, const RecordMap* saved_records,
               bool remove_leavers = true);
  // First non-periodic axis along which particle i lies beyond the domain margin, or -1.
  int OutsideAxis(int32_t i) const;
  bool IsMembraneMember(int32_t i) const;
  // True if free particle i, not a membrane member, lies beyond the domain margin.
  bool IsLeaver(int32_t i) const;
  // True if fixed particle i, not a membrane member, follows a wall that has been removed.
  bool IsGluedOnRemovedWall(int32_t i) const;
  bool AnyGluedOnRemovedWall() const;
  // Evaluates all forces; with `closing_half_kick` > 0 also applies velocity Verlet's closing
  // half kick in the same pass and records the first particle breaking a guard.
  void ComputeForces(double closing_half_kick);
  template <bool kLevelSet>
  void ComputeForcesImpl(double closing_half_kick);
  // Opening half kick (or the damped update, eq. 2.13-2.14) and drift (eq. 2.15) in one pass;
  // true if a particle moved more than half the skin since the last build.
  bool AdvanceFreeParticles();
  template <bool kLevelSet>
  bool AdvanceFreeParticlesImpl();
  void UpdateWalls();
  // Membrane members' indices in the current memory order (after each rebuild's permutation).
  void IndexMembraneMembers();
  // Bond and pressure loads of all membranes, added to the members' force and torque; with
  // `closing_half_kick` > 0 also their share of velocity Verlet's closing half kick.
  void AddMembraneLoads(double closing_half_kick);
  // Fills wall_out_of_reach_ for the current positions (part of every neighbour-list build).
  void MarkWallsOutOfReach();
  absl::Status CheckGuards() const;
  // How far outside the box (non-periodic axes) a particle may go before the guard trips [m]:
  // the configured distance, or one box diagonal.
  double OutsideDomainMargin() const;
  absl::flat_hash_map<std::pair<int64_t, int64_t>, ContactHistory> CollectPairHistories() const;
  // LS pairs' records keyed by (smaller id, larger id), oriented smaller-id-first.
  RecordMap CollectLevelSetRecords() const;
  // Contact of pair `pair` (first i, second j) when one of them is an LS body; scatters like the
  // sphere kernel. Returns the overlap / smaller radius for the guard.
  double LevelSetPair(int32_t i, int32_t j, int64_t pair, int32_t block_end, double dt);
  // Sphere pairs of the rows of force block [block_begin, block_end), through the batch kernel
  // (sphere_pair_batch.cc); scatters exactly as the scalar row loop does and raises
  // *worst_ratio / *worst_pair like it.
  // Returns the number of touching pairs found in the block.
  int64_t SpherePairRowsBatched(int32_t block_begin, int32_t block_end, double dt,
                                double* worst_ratio, int64_t* worst_pair);
  // block_work_prefix_ from the blocks' rows, listed pairs and touching pairs (block_touching_).
  void EstimateBlockWork();
  // Chooses the sphere-pair kernel from the settings and the pair table (constructor).
  void ChoosePairKernel();
  // Wall `w` against LS body i (`body` = BodyView(i), built once for all walls): adds to `force`
  // and `torque`.
  void LevelSetWall(int32_t i, const ContactBody& body, int w, double dt, Eigen::Vector3d* force,
                    Eigen::Vector3d* torque);
  ContactBody BodyView(int32_t i, const Eigen::Vector3d& shift) const;
  // Opening half kick (or damped update) and rotation of free LS body i (not the drift).
  void AdvanceLevelSetBody(int32_t i, bool damped, double keep, double gain);
  // ω = R diag(1/I) Rᵀ L for 3D LS body i.
  void SyncAngularVelocity(int32_t i);

  SystemSettings settings_;
  Particles particles_;
  std::vector<WallEntry> walls_;
  PairTable pairs_;
  VerletList list_;
  std::vector<uint8_t> pairable_;
  ShapeTable shapes_;
  bool has_level_set_ = false;
  // Contact points of LS pairs (indexed by pair; empty vectors for sphere pairs) and of LS
  // bodies' wall contacts (index i * walls + w); both empty when there are no LS bodies.
  std::vector<std::vector<LevelSetContactRecord>> level_set_pair_records_;
  // Per pair: which surface nodes the last full LS-LS search found near the other body (cost
  // only; dropped at every neighbour-list rebuild and never checkpointed).
  std::vector<LevelSetNodeCache> level_set_node_caches_;
  std::vector<LevelSetNodeCache> level_set_wall_node_caches_;  // per (particle, wall), likewise
  std::vector<std::vector<LevelSetContactRecord>> level_set_wall_records_;

  // The batch kernel's coefficient rows, indexed like PairTable (a * materials + b), and
  // whether sphere pairs go through it (no LS bodies, every pair's law expressible there).
  std::vector<HookeBatchCoefficients> batch_coefficients_;
  bool batch_pairs_ = false;
  HookeBatchIsa batch_isa_ = HookeBatchIsa::kSse2;

  // Per-pair slots (see the determinism note above).
  std::vector<ContactHistory> pair_history_;
  std::vector<Eigen::Vector3d> pair_force_;          // on first member (touching pairs)
  // Crossing pairs (the first member in an earlier force block than the second) get slots k
  // grouped by the second member, in increasing pair order within a group; particle j's are
  // [crossing_offsets_[j], crossing_offsets_[j + 1]). Built with the neighbour list.
  std::vector<int64_t> crossing_offsets_;
  std::vector<int64_t> pair_crossing_slot_;  // per pair: its slot k, or -1
  // A crossing pair's share for its second member, stored by slot rather than by pair, so that
  // phase 2 of the force pass reads it in order: phase 1 scatters the stores, which do not
  // stall as scattered loads do. `crossing_pass_[k]` names the force pass that wrote slot k;
  // only slots of the current pass (the pair touched) are summed.
  std::vector<Eigen::Vector3d> crossing_force_;          // the pair's force on its first member
  std::vector<Eigen::Vector3d> crossing_torque_second_;  // torque on its second member
  std::vector<int64_t> crossing_pass_;
  int64_t force_pass_ = 0;
  void StoreCrossing(int64_t pair, const Eigen::Vector3d& force,
                     const Eigen::Vector3d& torque_second) {
    const int64_t k = pair_crossing_slot_[pair];
    crossing_force_[k] = force;
    crossing_torque_second_[k] = torque_second;
    crossing_pass_[k] = force_pass_;
  }
  std::vector<uint8_t> pair_touching_;
  // The list and pair state of the build before, for carrying histories over (Rebuild).
  VerletList previous_list_;
  std::vector<ContactHistory> previous_pair_history_;
  std::vector<uint8_t> previous_pair_touching_;
  // Particle-wall contacts, dense: index i * walls + w.
  std::vector<ContactHistory> wall_history_;
  std::vector<Eigen::Vector3d> wall_force_;
  // Per (particle, wall) slot, set at each neighbour-list build: 1 when the wall's surface
  // cannot move (Wall::SurfaceInvariantUnderMotion: static, or a drum's mantle turning about
  // its axis) and the sphere's surface (an LS body's bounding sphere) is more than skin/2 from
  // it. The wall distance changes by at most the centre's displacement, which stays below
  // skin/2 until the next build, so such a pair cannot touch before then and the force pass
  // skips it.
  std::vector<uint8_t> wall_out_of_reach_;
  // Each wall's motion at the current step, evaluated once for all its glued particles.
  std::vector<RigidMotionAt> wall_motions_;
  // Prefix sums of the force blocks' work estimates, for handing contiguous block ranges of
  // equal estimated work to the threads (EstimateBlockWork, before each force pass), and each
  // block's touching pairs: counted at each build, then as the last force pass found them.
  std::vector<int64_t> block_work_prefix_;
  std::vector<int64_t> block_touching_;

  double time_ = 0.0;
  int64_t step_ = 0;
  int64_t rebuild_count_ = 0;
  int64_t removed_particle_count_ = 0;
  int64_t removed_glued_count_ = 0;
  // A removed wall still has glued beads: the next Step rebuilds and drops them.
  bool glued_on_removed_wall_ = false;
  // Largest overlap / min radius seen in the last force evaluation, and where.
  double worst_overlap_ratio_ = 0.0;
  int64_t worst_overlap_pair_ = -1;
  // Lowest index of a free particle with a non-finite state / outside the domain, or n.
  int32_t first_non_finite_ = INT32_MAX;
  int32_t first_outside_ = INT32_MAX;

  std::vector<Membrane> membranes_;
  std::vector<std::vector<int32_t>> membrane_member_index_;  // per membrane, per member
  // Per particle in the current memory order: 1 for membrane members (empty without membranes).
  std::vector<uint8_t> is_membrane_member_;
  MembraneKinematics membrane_kinematics_;                    // scratch, member order
  MembraneLoads membrane_loads_;                              // scratch, member order
};

}  // namespace granular

#endif  // GRANULAR_SIM_DEM_SYSTEM_H_
