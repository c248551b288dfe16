#include "granular/sim/dem_system.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "granular/common/check.h"
#include "granular/common/thread_team.h"
#include "granular/contact/rolling_resistance.h"
#include "granular/integrate/rigid_body.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granular {
namespace {

struct ContactResponse {
  Eigen::Vector3d force;          // on body 1
  Eigen::Vector3d rolling_torque; // on body 1
};

// One contact law evaluation shared by pair and wall contacts.
[[gnu::always_inline]] inline ContactResponse EvaluateContact(const PairParameters& params, bool with_rolling,
                                const Eigen::Vector3d& normal, double overlap,
                                const Eigen::Vector3d& relative_velocity,
                                const Eigen::Vector3d& relative_angular_velocity,
                                double effective_mass, double effective_radius, double dt,
                                ContactHistory& history) {
  const ContactGeometry geometry{normal, overlap, relative_velocity, effective_mass};
  const ContactForce force = HookeContactForce(params, geometry, dt, history);
  ContactResponse response;
  response.force = force.normal_force + force.tangential_force;
  response.rolling_torque =
      with_rolling ? RollingResistanceTorque(params, normal, relative_angular_velocity,
                                             effective_radius, force.normal_magnitude, dt,
                                             history)
                   : Eigen::Vector3d::Zero();
  return response;
}

}  // namespace

DemSystem::DemSystem(const SystemSettings& settings, Particles particles,
                     std::vector<WallEntry> walls, PairTable pairs, ShapeTable shapes)
    : settings_(settings),
      particles_(std::move(particles)),
      walls_(std::move(walls)),
      pairs_(std::move(pairs)),
      shapes_(std::move(shapes)) {
#ifdef _OPENMP
  if (settings_.threads > 0) omp_set_num_threads(settings_.threads);
#endif
  wall_history_.assign(static_cast<size_t>(particles_.size()) * walls_.size(), ContactHistory{});
  wall_force_.assign(wall_history_.size(), Eigen::Vector3d::Zero());
  const int shape_count = shapes_ ? static_cast<int>(shapes_->size()) : 0;
  for (int32_t i = 0; i < particles_.size(); ++i) {
    const int32_t shape = particles_.shape[i];
    if (shape == Particles::kSphere) continue;
    if (shape < 0 || shape >= shape_count) {
      internal::CheckFailed(__FILE__, __LINE__, "shape index in the shape table",
                            absl::StrCat("particle id ", particles_.id[i], ": shape ", shape)
                                .c_str());
    }
    GRANULAR_CHECK((*shapes_)[shape].dimension == settings_.dimension,
                   "a level-set shape has another dimension than the system");
    GRANULAR_CHECK(particles_.is_free(i) || particles_.motion_group[i] == Particles::kStaticGroup,
                   "level-set bodies cannot follow a wall's prescribed motion");
    has_level_set_ = true;
  }
  ChoosePairKernel();
  if (has_level_set_) {
    level_set_wall_records_.assign(wall_history_.size(), {});
    if (settings_.level_set_contact.options.rule == LevelSetContactRule::kAreaWeighted) {
      GRANULAR_CHECK(settings_.level_set_contact.reference_area > 0.0,
                     "the area-weighted LS contact rule needs a reference area > 0");
    }
  }
}

void DemSystem::SetMembranes(std::vector<Membrane> membranes) {
  GRANULAR_CHECK(membranes.empty() || settings_.dimension == 3, "membranes need a 3D system");
  membranes_ = std::move(membranes);
  for (Membrane& membrane : membranes_) {
    membrane.shear_displacements.resize(membrane.bonds.size(), Eigen::Vector3d::Zero());
  }
  IndexMembraneMembers();
}

void DemSystem::IndexMembraneMembers() {
  membrane_member_index_.resize(membranes_.size());
  is_membrane_member_.clear();
  if (membranes_.empty()) return;
  is_membrane_member_.assign(particles_.size(), 0);
  absl::flat_hash_map<int64_t, int32_t> index_of_id;
  index_of_id.reserve(particles_.size());
  for (int32_t i = 0; i < particles_.size(); ++i) index_of_id[particles_.id[i]] = i;
  for (size_t m = 0; m < membranes_.size(); ++m) {
    std::vector<int32_t>& index = membrane_member_index_[m];
    index.resize(membranes_[m].member_ids.size());
    for (size_t k = 0; k < index.size(); ++k) {
      const auto it = index_of_id.find(membranes_[m].member_ids[k]);
      if (it == index_of_id.end() || particles_.is_level_set(it->second)) {
        internal::CheckFailed(__FILE__, __LINE__, "membrane members are spheres of the system",
                              absl::StrCat("membrane '", membranes_[m].name, "' member id ",
                                           membranes_[m].member_ids[k])
                                  .c_str());
      }
      index[k] = it->second;
      is_membrane_member_[it->second] = 1;
    }
  }
}

void DemSystem::AddMembraneLoads(double closing_half_kick) {
  Particles& p = particles_;
  MembraneKinematics& kinematics = membrane_kinematics_;
  for (size_t m = 0; m < membranes_.size(); ++m) {
    const std::vector<int32_t>& index = membrane_member_index_[m];
    const size_t count = index.size();
    kinematics.position.resize(count);
    kinematics.velocity.resize(count);
    kinematics.angular_velocity.resize(count);
    for (size_t k = 0; k < count; ++k) {
      kinematics.position[k] = p.position[index[k]];
      kinematics.velocity[k] = p.velocity[index[k]];
      kinematics.angular_velocity[k] = p.angular_velocity[index[k]];
    }
    ComputeMembraneLoads(kinematics, membranes_[m].pressure.PressureAt(time_),
                         settings_.time_step, &membranes_[m], &membrane_loads_);
    for (size_t k = 0; k < count; ++k) {
      const int32_t i = index[k];
      if (!p.is_free(i)) continue;
      p.force[i] += membrane_loads_.force[k];
      p.torque[i] += membrane_loads_.torque[k];
      if (closing_half_kick > 0.0) {
        p.velocity[i] += closing_half_kick * p.inverse_mass[i] * membrane_loads_.force[k];
        p.angular_velocity[i] +=
            closing_half_kick * p.inverse_inertia[i] * membrane_loads_.torque[k];
      }
    }
  }
}

double DemSystem::MembraneVolume(int m) const {
  std::vector<Eigen::Vector3d> positions;
  for (int32_t i : membrane_member_index_[m]) positions.push_back(particles_.position[i]);
  return EnclosedVolume(membranes_[m].triangles, positions);
}

void DemSystem::SyncAngularVelocity(int32_t i) {
  Particles& p = particles_;
  const Eigen::Matrix3d rotation = p.orientation[i].toRotationMatrix();
  p.angular_velocity[i] =
      rotation * (rotation.transpose() * p.angular_momentum[i])
                     .cwiseProduct(p.inverse_principal_inertia[i]);
}

void DemSystem::Initialize() {
  if (has_level_set_ && settings_.dimension == 3) {
    for (int32_t i = 0; i < particles_.size(); ++i) {
      if (!particles_.is_level_set(i) || !particles_.is_free(i)) continue;
      particles_.angular_momentum[i] = AngularMomentumFromVelocity(
          particles_.orientation[i], particles_.inverse_principal_inertia[i].cwiseInverse(),
          particles_.angular_velocity[i]);
      SyncAngularVelocity(i);
    }
  }
  UpdateWalls();
  ApplyPrescribedMotion();
  Rebuild(nullptr, nullptr);
  ComputeForces(0.0);
}

SystemState DemSystem::Save() const {
  SystemState state;
  state.step = step_;
  state.time = time_;
  state.particles = particles_;
  for (const WallEntry& wall : walls_) state.wall_active.push_back(wall.active ? 1 : 0);
  const auto histories = CollectPairHistories();
  state.pair_histories.assign(histories.begin(), histories.end());
  // Hash-map order is not part of the contract; sort so checkpoint bytes are reproducible.
  std::sort(state.pair_histories.begin(), state.pair_histories.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  state.wall_histories = wall_history_;
  if (has_level_set_) {
    const RecordMap records = CollectLevelSetRecords();
    state.level_set_pair_records.assign(records.begin(), records.end());
    std::sort(state.level_set_pair_records.begin(), state.level_set_pair_records.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    state.level_set_wall_records = level_set_wall_records_;
  }
  for (const Membrane& membrane : membranes_) {
    state.membrane_shear_displacements.push_back(membrane.shear_displacements);
  }
  return state;
}

void DemSystem::Restore(const SystemState& state) {
  step_ = state.step;
  time_ = state.time;
  particles_ = state.particles;
  for (size_t w = 0; w < walls_.size(); ++w) walls_[w].active = state.wall_active[w] != 0;
  wall_history_ = state.wall_histories;
  wall_force_.assign(wall_history_.size(), Eigen::Vector3d::Zero());
  for (WallEntry& wall : walls_) wall.geometry.UpdatePose(time_);
  HistoryMap histories(state.pair_histories.begin(), state.pair_histories.end());
  RecordMap records(state.level_set_pair_records.begin(), state.level_set_pair_records.end());
  if (has_level_set_) {
    level_set_wall_records_ = state.level_set_wall_records;
    level_set_wall_records_.resize(wall_history_.size());
  }
  GRANULAR_CHECK(state.membrane_shear_displacements.size() == membranes_.size(),
                 "the saved state has another number of membranes than the system");
  for (size_t m = 0; m < membranes_.size(); ++m) {
    GRANULAR_CHECK(state.membrane_shear_displacements[m].size() == membranes_[m].bonds.size(),
                   "a saved membrane has another number of bonds than the system's");
    membranes_[m].shear_displacements = state.membrane_shear_displacements[m];
  }
  // Forces were saved with the particles: the rebuild must not re-evaluate contacts (that would
  // advance the springs a second time).
  Rebuild(&histories, &records, /*remove_leavers=*/false);
  // Saved between a wall's removal and the step that drops its beads: that step still drops them.
  glued_on_removed_wall_ = AnyGluedOnRemovedWall();
}

DemSystem::RecordMap DemSystem::CollectLevelSetRecords() const {
  RecordMap records;
  if (!has_level_set_ || pair_touching_.empty()) return records;
  for (int32_t i = 0; i < particles_.size(); ++i) {
    for (int64_t p = list_.row_begin(i); p < list_.row_begin(i + 1); ++p) {
      if (!pair_touching_[p] || level_set_pair_records_[p].empty()) continue;
      const int64_t id_i = particles_.id[i];
      const int64_t id_j = particles_.id[list_.second(p)];
      std::vector<LevelSetContactRecord> pair_records = level_set_pair_records_[p];
      if (id_i > id_j) SwapLevelSetRecords(&pair_records);
      records[{std::min(id_i, id_j), std::max(id_i, id_j)}] = std::move(pair_records);
    }
  }
  return records;
}

absl::flat_hash_map<std::pair<int64_t, int64_t>, ContactHistory>
DemSystem::CollectPairHistories() const {
  absl::flat_hash_map<std::pair<int64_t, int64_t>, ContactHistory> histories;
  // Before the first build (Initialize) the list has no rows to read.
  if (pair_touching_.empty()) return histories;
  // Sized once rather than grown (growing it cost ~1.5 % of a drum run when rebuilds used it).
  histories.reserve(std::count(pair_touching_.begin(), pair_touching_.end(), uint8_t{1}));
  for (int32_t i = 0; i < particles_.size(); ++i) {
    for (int64_t p = list_.row_begin(i); p < list_.row_begin(i + 1); ++p) {
      if (!pair_touching_[p]) continue;
      const int64_t id_i = particles_.id[i];
      const int64_t id_j = particles_.id[list_.second(p)];
      // Kept as seen from the smaller id.
      histories[{std::min(id_i, id_j), std::max(id_i, id_j)}] =
          id_i > id_j ? pair_history_[p].SeenFromOtherBody() : pair_history_[p];
    }
  }
  return histories;
}

int DemSystem::OutsideAxis(int32_t i) const {
  const double margin = OutsideDomainMargin();
  for (int axis = 0; axis < 3; ++axis) {
    if (settings_.box.periodic[axis]) continue;
    const double x = particles_.position[i][axis];
    if (x < settings_.box.min[axis] - margin || x > settings_.box.max[axis] + margin) return axis;
  }
  return -1;
}

bool DemSystem::IsMembraneMember(int32_t i) const {
  return static_cast<size_t>(i) < is_membrane_member_.size() && is_membrane_member_[i];
}

bool DemSystem::IsLeaver(int32_t i) const {
  return particles_.is_free(i) && !IsMembraneMember(i) && OutsideAxis(i) >= 0;
}

bool DemSystem::IsGluedOnRemovedWall(int32_t i) const {
  // A membrane's fixed members stay: dropping one would tear the membrane's bonds.
  const int32_t group = particles_.motion_group[i];
  return group >= 0 && !IsMembraneMember(i) && !walls_[group].active;
}

bool DemSystem::AnyGluedOnRemovedWall() const {
  for (int32_t i = 0; i < particles_.size(); ++i) {
    if (IsGluedOnRemovedWall(i)) return true;
  }
  return false;
}

void DemSystem::RemoveWall(int w) {
  walls_[w].active = false;
  glued_on_removed_wall_ = AnyGluedOnRemovedWall();
}

void DemSystem::StartWallRotation(int w, double time) {
  PrescribedRotationMotion motion = walls_[w].geometry.rotation();
  GRANULAR_CHECK(walls_[w].geometry.has_rotation() && std::isinf(motion.start_time));
  motion.start_time = time;
  walls_[w].geometry.set_rotation(motion);
}

void DemSystem::StartWallTranslation(int w, double time) {
  PrescribedTranslationMotion motion = walls_[w].geometry.translation();
  GRANULAR_CHECK(walls_[w].geometry.has_translation() && std::isinf(motion.start_time));
  motion.start_time = time;
  walls_[w].geometry.set_translation(motion);
}

void DemSystem::Rebuild(const HistoryMap* saved_histories, const RecordMap* saved_records,
                        bool remove_leavers) {
  // Between two builds nothing reorders the particles, so a rebuild can carry each touching
  // pair's history from the old list to the new one by index (the old list is kept until the
  // new one is built): no map of every contact, and rows carried in parallel. A checkpoint's
  // histories come keyed by particle ids instead.
  const bool carry_by_index =
      saved_histories == nullptr && list_.row_count() == particles_.size() &&
      static_cast<int64_t>(pair_touching_.size()) == list_.pair_count();
  HistoryMap histories;
  if (saved_histories != nullptr) {
    histories = *saved_histories;
  } else if (!carry_by_index) {
    histories = CollectPairHistories();
  }
  RecordMap records = saved_records != nullptr ? *saved_records : CollectLevelSetRecords();

  for (int32_t i = 0; i < particles_.size(); ++i) {
    particles_.position[i] = settings_.box.Wrap(particles_.position[i]);
  }
  double max_radius = 0.0;
  for (double r : particles_.radius) max_radius = std::max(max_radius, r);
  std::vector<int32_t> order =
      VerletList::SpatialOrder(particles_.position, particles_.id, settings_.box,
                               2.0 * max_radius + settings_.neighbor_skin);
  if (remove_leavers && settings_.remove_particles_leaving_domain) {
    const size_t before = order.size();
    order.erase(std::remove_if(order.begin(), order.end(), [&](int32_t i) { return IsLeaver(i); }),
                order.end());
    removed_particle_count_ += static_cast<int64_t>(before - order.size());
  }
  if (remove_leavers && glued_on_removed_wall_) {
    const size_t before = order.size();
    order.erase(std::remove_if(order.begin(), order.end(),
                               [&](int32_t i) { return IsGluedOnRemovedWall(i); }),
                order.end());
    removed_glued_count_ += static_cast<int64_t>(before - order.size());
    glued_on_removed_wall_ = false;
  }
  // wall slots are permuted (and, for dropped particles, discarded) with the particles below.
  particles_.Permute(order);
  const size_t wall_count = walls_.size();
  if (wall_count > 0) {
    std::vector<ContactHistory> permuted(order.size() * wall_count);
    for (size_t k = 0; k < order.size(); ++k) {
      for (size_t w = 0; w < wall_count; ++w) {
        permuted[k * wall_count + w] = wall_history_[order[k] * wall_count + w];
      }
    }
    wall_history_.swap(permuted);
    std::vector<Eigen::Vector3d> permuted_forces(order.size() * wall_count);
    for (size_t k = 0; k < order.size(); ++k) {
      for (size_t w = 0; w < wall_count; ++w) {
        permuted_forces[k * wall_count + w] = wall_force_[order[k] * wall_count + w];
      }
    }
    wall_force_.swap(permuted_forces);
    if (has_level_set_) {
      std::vector<std::vector<LevelSetContactRecord>> permuted_records(order.size() * wall_count);
      for (size_t k = 0; k < order.size(); ++k) {
        for (size_t w = 0; w < wall_count; ++w) {
          permuted_records[k * wall_count + w].swap(
              level_set_wall_records_[order[k] * wall_count + w]);
        }
      }
      level_set_wall_records_.swap(permuted_records);
    }
  }

  pairable_.resize(particles_.size());
  for (int32_t i = 0; i < particles_.size(); ++i) pairable_[i] = particles_.is_free(i) ? 1 : 0;
  // The old list and its pair state become the previous ones; their buffers are reused.
  std::swap(list_, previous_list_);
  pair_history_.swap(previous_pair_history_);
  pair_touching_.swap(previous_pair_touching_);
  list_.Build(particles_.position, particles_.radius, pairable_, settings_.box,
              settings_.neighbor_skin);
  ++rebuild_count_;

  MarkWallsOutOfReach();

  const int64_t pair_count = list_.pair_count();
  pair_history_.assign(pair_count, ContactHistory{});
  pair_force_.assign(pair_count, Eigen::Vector3d::Zero());
  pair_touching_.assign(pair_count, 0);
  if (has_level_set_) {
    level_set_pair_records_.clear();
    level_set_pair_records_.resize(pair_count);
    level_set_node_caches_.clear();
    level_set_node_caches_.resize(pair_count);
    level_set_wall_node_caches_.clear();
    level_set_wall_node_caches_.resize(static_cast<size_t>(particles_.size()) * walls_.size());
  }
  const int32_t n = particles_.size();
  const int32_t block_size = force_block_size();
  crossing_offsets_.assign(n + 1, 0);
  pair_crossing_slot_.assign(pair_count, -1);
  int64_t crossing_count = 0;
  for (int32_t j = 0; j < n; ++j) {
    const int32_t block_begin = (j / block_size) * block_size;
    for (int64_t k = list_.transposed_begin(j); k < list_.transposed_begin(j + 1); ++k) {
      const int64_t pair = list_.transposed_pair(k);
      if (list_.first_of(pair) < block_begin) pair_crossing_slot_[pair] = crossing_count++;
    }
    crossing_offsets_[j + 1] = crossing_count;
  }
  crossing_force_.assign(crossing_count, Eigen::Vector3d::Zero());
  crossing_torque_second_.assign(crossing_count, Eigen::Vector3d::Zero());
  crossing_pass_.assign(crossing_count, -1);
  if (carry_by_index) {
    // Particle k of the new order was particle order[k] of the old one; an old pair is stored
    // under its member first in memory, with its history seen from that member.
#pragma omp parallel for schedule(static)
    for (int32_t i = 0; i < n; ++i) {
      const int32_t old_i = order[i];
      for (int64_t p = list_.row_begin(i); p < list_.row_begin(i + 1); ++p) {
        const int32_t old_j = order[list_.second(p)];
        const int64_t old_pair =
            previous_list_.FindPair(std::min(old_i, old_j), std::max(old_i, old_j));
        if (old_pair < 0 || !previous_pair_touching_[old_pair]) continue;
        const ContactHistory& history = previous_pair_history_[old_pair];
        pair_history_[p] = old_i > old_j ? history.SeenFromOtherBody() : history;
        pair_touching_[p] = 1;
      }
    }
  } else {
    for (int32_t i = 0; i < n; ++i) {
      for (int64_t p = list_.row_begin(i); p < list_.row_begin(i + 1); ++p) {
        const int64_t id_i = particles_.id[i];
        const int64_t id_j = particles_.id[list_.second(p)];
        const auto it = histories.find({std::min(id_i, id_j), std::max(id_i, id_j)});
        if (it == histories.end()) continue;
        pair_history_[p] = id_i > id_j ? it->second.SeenFromOtherBody() : it->second;
        pair_touching_[p] = 1;
      }
    }
  }
  if (has_level_set_) {
    for (int32_t i = 0; i < particles_.size(); ++i) {
      for (int64_t p = list_.row_begin(i); p < list_.row_begin(i + 1); ++p) {
        const int64_t id_i = particles_.id[i];
        const int64_t id_j = particles_.id[list_.second(p)];
        const auto it = records.find({std::min(id_i, id_j), std::max(id_i, id_j)});
        if (it == records.end()) continue;
        level_set_pair_records_[p] = it->second;
        if (id_i > id_j) SwapLevelSetRecords(&level_set_pair_records_[p]);
        pair_touching_[p] = 1;
      }
    }
  }
  // The carried contacts stand in for the first force pass's count.
  const int32_t block_count = (n + block_size - 1) / block_size;
  block_touching_.assign(block_count, 0);
  for (int32_t block = 0; block < block_count; ++block) {
    const int32_t end = std::min(n, (block + 1) * block_size);
    for (int64_t pair = list_.row_begin(block * block_size); pair < list_.row_begin(end); ++pair) {
      block_touching_[block] += pair_touching_[pair];
    }
  }
  IndexMembraneMembers();
  // Pair force slots start empty: a normal step recomputes them right after this; Restore keeps
  // the saved per-particle forces, so slots (used only by snapshots) fill at the next step.
}

void DemSystem::MarkWallsOutOfReach() {
  const int32_t n = particles_.size();
  const int wall_count = static_cast<int>(walls_.size());
  wall_out_of_reach_.assign(static_cast<size_t>(n) * wall_count, 0);
  const double reach = 0.5 * settings_.neighbor_skin;
  for (int w = 0; w < wall_count; ++w) {
    const Wall& wall = walls_[w].geometry;
    // A drum's mantle turns but stays where it is: a distance to it keeps its bound.
    if (!wall.SurfaceInvariantUnderMotion()) continue;
#pragma omp parallel for schedule(static)
    for (int32_t i = 0; i < n; ++i) {
      if (!particles_.is_free(i)) continue;
      const size_t slot = static_cast<size_t>(i) * wall_count + w;
      // An LS body's radius is its bounding radius, which holds every node in any orientation.
      if (wall.Proximity(particles_.position[i]).distance - particles_.radius[i] > reach) {
        wall_out_of_reach_[slot] = 1;
        // What the force pass would record for a pair that does not touch.
        wall_history_[slot] = ContactHistory{};
        wall_force_[slot].setZero();
        if (has_level_set_ && particles_.is_level_set(i)) level_set_wall_records_[slot].clear();
      }
    }
  }
}

void DemSystem::UpdateWalls() {
  for (WallEntry& wall : walls_) {
    wall.geometry.UpdatePose(time_);
    if (wall.active && wall.remove_at_time > 0.0 && time_ >= wall.remove_at_time) {
      wall.active = false;
      glued_on_removed_wall_ = AnyGluedOnRemovedWall();
    }
  }
}

bool DemSystem::ApplyPrescribedMotion() {
  wall_motions_.resize(walls_.size());
  for (size_t w = 0; w < walls_.size(); ++w) {
    wall_motions_[w] = walls_[w].geometry.MotionAt(time_);
  }
  bool moved_far = false;
  const int32_t n = particles_.size();
#pragma omp parallel for schedule(static) reduction(|| : moved_far)
  for (int32_t i = 0; i < n; ++i) {
    const int32_t group = particles_.motion_group[i];
    if (group < 0) continue;  // free, or static fixed
    const RigidMotionAt& motion = wall_motions_[group];
    if (!motion.rotates && !motion.translates) continue;
    particles_.position[i] = motion.MovedPoint(particles_.reference_position[i]);
    particles_.velocity[i] = motion.VelocityAt(particles_.position[i]);
    particles_.angular_velocity[i] = motion.angular_velocity;
    moved_far = moved_far || list_.MovedTooFar(i, particles_.position[i]);
  }
  return moved_far;
}

void DemSystem::ComputeForces(double closing_half_kick) {
  // Two instantiations: without LS bodies the sphere kernel compiles exactly as before.
  if (has_level_set_) {
    ComputeForcesImpl<true>(closing_half_kick);
  } else {
    ComputeForcesImpl<false>(closing_half_kick);
  }
  if (!membranes_.empty()) AddMembraneLoads(closing_half_kick);
}

void DemSystem::EstimateBlockWork() {
  // A touching pair costs the contact law and its scatter on top of the touching test that
  // every listed pair costs: about four times the test (perf of a walled lite drum, session 38:
  // batch kernel and scatter 33 % of the samples, the test 13 %, at about two listed pairs per
  // contact). With listed pairs alone the dense bed's blocks were underestimated, and in a drum
  // one thread of two waited for the other through 28 % of its time.
  constexpr int64_t kTouchingPairWork = 4;
  const int32_t n = particles_.size();
  const int32_t block_size = force_block_size();
  const int32_t block_count = (n + block_size - 1) / block_size;
  block_touching_.resize(block_count, 0);  // sized at each build; kept in step with n here too
  block_work_prefix_.assign(block_count + 1, 0);
  for (int32_t block = 0; block < block_count; ++block) {
    const int32_t begin = block * block_size;
    const int32_t end = std::min(n, begin + block_size);
    block_work_prefix_[block + 1] = block_work_prefix_[block] + (end - begin) +
                                    (list_.row_begin(end) - list_.row_begin(begin)) +
                                    kTouchingPairWork * block_touching_[block];
  }
}

template <bool kLevelSet>
void DemSystem::ComputeForcesImpl(double closing_half_kick) {
  const double dt = settings_.time_step;
  const int32_t n = particles_.size();
  Particles& p = particles_;
  const int32_t block_size = force_block_size();
  const int32_t block_count = (n + block_size - 1) / block_size;
  ++force_pass_;

  // Phase 1, per block of rows: contacts whose both members lie in the block scatter straight
  // into the block's force/torque accumulators (p.force / p.torque, zeroed first); contacts
  // reaching into a later block leave their share for particle j in its crossing slot. The block
  // size is a constant, so which pairs are "crossing" never depends on the thread count.
  double worst_ratio = 0.0;
  int64_t worst_pair = -1;
  EstimateBlockWork();
#pragma omp parallel
  {
    double thread_worst_ratio = 0.0;
    int64_t thread_worst_pair = -1;
    // A contiguous range of blocks per thread, of about equal estimated work: no dispatch per
    // block and no cache lines shared between threads but at the range ends. Which thread
    // runs a block never changes what the block computes.
    const int64_t total_work = block_work_prefix_.back();
    const ThreadTeamPlace place = CurrentThreadTeamPlace();
    const int threads = place.threads, thread = place.thread;
    auto range_start = [&](int t) {
      const int64_t target = total_work * t / threads;
      return static_cast<int32_t>(
          std::lower_bound(block_work_prefix_.begin(), block_work_prefix_.end() - 1, target) -
          block_work_prefix_.begin());
    };
    const int32_t first_block = thread == 0 ? 0 : range_start(thread);
    const int32_t last_block = thread == threads - 1 ? block_count : range_start(thread + 1);
    for (int32_t block = first_block; block < last_block; ++block) {
      const int32_t block_begin = block * block_size;
      const int32_t block_end = std::min(n, block_begin + block_size);
      for (int32_t i = block_begin; i < block_end; ++i) {
        p.force[i].setZero();
        p.torque[i].setZero();
      }
      if (!kLevelSet && batch_pairs_) {
        block_touching_[block] = SpherePairRowsBatched(block_begin, block_end, dt,
                                                       &thread_worst_ratio, &thread_worst_pair);
        continue;
      }
      int64_t touching = 0;
      for (int32_t i = block_begin; i < block_end; ++i) {
        for (int64_t pair = list_.row_begin(i); pair < list_.row_begin(i + 1); ++pair) {
          const int32_t j = list_.second(pair);
          const Eigen::Vector3d separation = p.position[i] - p.position[j] - list_.shift(pair);
          const double contact_distance = p.radius[i] + p.radius[j];
          const double distance_sq = separation.squaredNorm();
          if (distance_sq >= contact_distance * contact_distance) {
            // Slots of non-touching pairs are never read (readers check the flag), so only
            // the history needs clearing when a contact ends.
            if (pair_touching_[pair]) {
              pair_history_[pair] = ContactHistory{};
              pair_touching_[pair] = 0;
              if (kLevelSet) level_set_pair_records_[pair].clear();
            }
            continue;
          }
          // (shape_i & shape_j) >= 0 iff either is an LS body (kSphere is -1, all bits set).
          ++touching;
          if (kLevelSet && (p.shape[i] & p.shape[j]) >= 0) {
            const double ratio = LevelSetPair(i, j, pair, block_end, dt);
            if (ratio > thread_worst_ratio) {
              thread_worst_ratio = ratio;
              thread_worst_pair = pair;
            }
            continue;
          }
          pair_touching_[pair] = 1;
          const double distance = std::sqrt(distance_sq);
          const Eigen::Vector3d normal = separation * (1.0 / distance);
          const double overlap = contact_distance - distance;
          const double lever_i = p.radius[i] - 0.5 * overlap;
          const double lever_j = p.radius[j] - 0.5 * overlap;
          const Eigen::Vector3d relative_velocity =
              p.velocity[i] - p.velocity[j] -
              (lever_i * p.angular_velocity[i] + lever_j * p.angular_velocity[j]).cross(normal);
          const double effective_mass = 1.0 / (p.inverse_mass[i] + p.inverse_mass[j]);
          const double effective_radius = p.radius[i] * p.radius[j] / contact_distance;
          const PairParameters& params = pairs_.Get(p.material[i], p.material[j]);
          const ContactResponse response = EvaluateContact(
              params, true, normal, overlap, relative_velocity,
              p.angular_velocity[i] - p.angular_velocity[j], effective_mass, effective_radius,
              dt, pair_history_[pair]);
          pair_force_[pair] = response.force;
          // Torque about each centre from the force at the contact point, plus rolling.
          const Eigen::Vector3d normal_cross_force = normal.cross(response.force);
          p.force[i] += response.force;
          p.torque[i] += -lever_i * normal_cross_force + response.rolling_torque;
          const Eigen::Vector3d torque_j = -lever_j * normal_cross_force - response.rolling_torque;
          if (j < block_end) {
            p.force[j] -= response.force;
            p.torque[j] += torque_j;
          } else {
            StoreCrossing(pair, response.force, torque_j);
          }
          const double ratio = overlap / std::min(p.radius[i], p.radius[j]);
          if (ratio > thread_worst_ratio) {
            thread_worst_ratio = ratio;
            thread_worst_pair = pair;
          }
        }
        // An LS body's walls join its row here rather than in phase 2: they cost as much as its
        // pairs (node loops), and phase 1's blocks share such work out between the threads.
        if (kLevelSet && p.is_level_set(i) && p.is_free(i)) {
          const ContactBody body = BodyView(i, Eigen::Vector3d::Zero());
          for (int w = 0; w < static_cast<int>(walls_.size()); ++w) {
            if (wall_out_of_reach_[static_cast<size_t>(i) * walls_.size() + w]) continue;
            LevelSetWall(i, body, w, dt, &p.force[i], &p.torque[i]);
          }
        }
      }
      block_touching_[block] = touching;
    }
#pragma omp critical
    {
      // max with the lowest pair index on ties: independent of how threads split the work.
      if (thread_worst_ratio > worst_ratio ||
          (thread_worst_ratio == worst_ratio && thread_worst_pair >= 0 &&
           (worst_pair < 0 || thread_worst_pair < worst_pair))) {
        worst_ratio = thread_worst_ratio;
        worst_pair = thread_worst_pair;
      }
    }
  }

  // Phase 2, per particle: gravity, then the crossing contributions in pair order (the crossing
  // slots, read in turn), then the block's own sum (with an LS body's walls), then a sphere's
  // walls. A fixed association order, whatever the threads.
  const int wall_count = static_cast<int>(walls_.size());
  const bool planar = settings_.dimension == 2;
  const double margin = OutsideDomainMargin();
  const Eigen::Vector3d outside_low = settings_.box.min - Eigen::Vector3d::Constant(margin);
  const Eigen::Vector3d outside_high = settings_.box.max + Eigen::Vector3d::Constant(margin);
  int32_t first_non_finite = n;
  int32_t first_outside = n;
#pragma omp parallel for schedule(static) reduction(min : first_non_finite, first_outside)
  for (int32_t i = 0; i < n; ++i) {
    if (!p.is_free(i)) continue;
    Eigen::Vector3d force = p.mass[i] * settings_.gravity;
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    for (int64_t k = crossing_offsets_[i]; k < crossing_offsets_[i + 1]; ++k) {
      if (crossing_pass_[k] != force_pass_) continue;  // not touching in this pass
      force -= crossing_force_[k];
      torque += crossing_torque_second_[k];
    }
    force += p.force[i];
    torque += p.torque[i];
    const bool level_set_body = kLevelSet && p.is_level_set(i);
    // (An LS body's walls were added to its row in phase 1.)
    for (int w = 0; w < (level_set_body ? 0 : wall_count); ++w) {
      const size_t slot = static_cast<size_t>(i) * wall_count + w;
      if (wall_out_of_reach_[slot]) continue;
      const WallEntry& wall = walls_[w];
      const WallProximity proximity =
          wall.active ? wall.geometry.Proximity(p.position[i]) : WallProximity{1e300, {}, {}};
      const double overlap = p.radius[i] - proximity.distance;
      if (!wall.active || overlap <= 0.0 || proximity.distance <= 0.0) {
        // A centre behind the wall has no well-defined contact; the guard reports it.
        wall_history_[slot] = ContactHistory{};
        wall_force_[slot].setZero();
        continue;
      }
      const Eigen::Vector3d& normal = proximity.normal;
      const double lever = p.radius[i] - overlap;  // centre to the wall surface
      const Eigen::Vector3d contact_point = p.position[i] - lever * normal;
      const Eigen::Vector3d relative_velocity =
          p.velocity[i] - lever * p.angular_velocity[i].cross(normal) -
          wall.geometry.VelocityAt(contact_point, time_);
      const PairParameters& params = pairs_.Get(p.material[i], wall.material);
      const ContactResponse response = EvaluateContact(
          params, wall.rolling_friction, normal, overlap, relative_velocity,
          p.angular_velocity[i] - wall.geometry.AngularVelocity(time_), p.mass[i], p.radius[i],
          dt, wall_history_[slot]);
      wall_force_[slot] = response.force;
      force += response.force;
      torque += -lever * normal.cross(response.force) + response.rolling_torque;
    }
    if (planar) {
      force.z() = 0.0;
      torque.x() = 0.0;
      torque.y() = 0.0;
    }
    particles_.force[i] = force;
    particles_.torque[i] = torque;
    if (closing_half_kick > 0.0) {
      p.velocity[i] += closing_half_kick * p.inverse_mass[i] * force;
      if (level_set_body && !planar) {
        p.angular_momentum[i] += closing_half_kick * torque;  // ApplyTorqueImpulse
        SyncAngularVelocity(i);
      } else {
        p.angular_velocity[i] += closing_half_kick * p.inverse_inertia[i] * torque;
      }
    }
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() ||
        !p.angular_velocity[i].allFinite()) {
      first_non_finite = std::min(first_non_finite, i);
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (!settings_.box.periodic[axis] &&
          (p.position[i][axis] < outside_low[axis] || p.position[i][axis] > outside_high[axis])) {
        first_outside = std::min(first_outside, i);
      }
    }
  }
  first_non_finite_ = first_non_finite;
  first_outside_ = first_outside;
  worst_overlap_ratio_ = worst_ratio;
  worst_overlap_pair_ = worst_pair;
}

ContactBody DemSystem::BodyView(int32_t i, const Eigen::Vector3d& shift) const {
  const Particles& p = particles_;
  ContactBody body;
  body.shape = p.is_level_set(i) ? &(*shapes_)[p.shape[i]] : nullptr;
  body.radius = p.radius[i];
  body.pose.position_W = p.position[i] + shift;
  body.pose.orientation_WB = p.orientation[i];
  body.velocity = p.velocity[i];
  body.angular_velocity = p.angular_velocity[i];
  return body;
}

double DemSystem::LevelSetPair(int32_t i, int32_t j, int64_t pair, int32_t block_end,
                               double dt) {
  Particles& p = particles_;
  auto not_touching = [&] {
    if (pair_touching_[pair]) {
      pair_history_[pair] = ContactHistory{};
      pair_touching_[pair] = 0;
    }
    return 0.0;
  };
  if (p.is_level_set(i) && p.is_level_set(j)) {
    // A resting pile lists many pairs whose node lists already rule contact out.
    Pose pose_i, pose_j;
    pose_i.position_W = p.position[i];
    pose_i.orientation_WB = p.orientation[i];
    pose_j.position_W = p.position[j] + list_.shift(pair);
    pose_j.orientation_WB = p.orientation[j];
    if (NodeCacheRulesOutContact(level_set_node_caches_[pair], (*shapes_)[p.shape[i]], pose_i,
                                 (*shapes_)[p.shape[j]], pose_j,
                                 settings_.level_set_contact.options)) {
      level_set_pair_records_[pair].clear();  // as LevelSetPairContact leaves them
      return not_touching();
    }
  }
  thread_local std::vector<LevelSetContactPoint> scratch;
  const double effective_mass = 1.0 / (p.inverse_mass[i] + p.inverse_mass[j]);
  const LevelSetContactResult result = LevelSetPairContact(
      BodyView(i, Eigen::Vector3d::Zero()), BodyView(j, list_.shift(pair)),
      pairs_.Get(p.material[i], p.material[j]), effective_mass, dt, settings_.level_set_contact,
      &level_set_pair_records_[pair], &scratch, &level_set_node_caches_[pair]);
  if (!result.touching) return not_touching();
  pair_touching_[pair] = 1;
  pair_force_[pair] = result.force;
  p.force[i] += result.force;
  p.torque[i] += result.torque_first;
  if (j < block_end) {
    p.force[j] -= result.force;
    p.torque[j] += result.torque_second;
  } else {
    StoreCrossing(pair, result.force, result.torque_second);
  }
  return result.max_overlap / std::min(p.radius[i], p.radius[j]);
}

void DemSystem::LevelSetWall(int32_t i, const ContactBody& body, int w, double dt,
                             Eigen::Vector3d* force, Eigen::Vector3d* torque) {
  const Particles& p = particles_;
  const size_t slot = static_cast<size_t>(i) * walls_.size() + w;
  const WallEntry& wall = walls_[w];
  std::vector<LevelSetContactRecord>& records = level_set_wall_records_[slot];
  wall_history_[slot] = ContactHistory{};  // LS bodies keep their wall history in `records`
  if (!wall.active) {
    records.clear();
    wall_force_[slot].setZero();
    return;
  }
  const LevelSetContactResult result = LevelSetWallContact(
      body, wall.geometry, time_,
      pairs_.Get(p.material[i], wall.material), p.mass[i], dt, settings_.level_set_contact,
      &records, &level_set_wall_node_caches_[slot]);
  wall_force_[slot] = result.force;
  *force += result.force;
  *torque += result.torque_first;
}

void DemSystem::AdvanceLevelSetBody(int32_t i, bool damped, double keep, double gain) {
  Particles& p = particles_;
  const double dt = settings_.time_step;
  const double half_dt = 0.5 * dt;
  if (damped) {
    p.velocity[i] = keep * p.velocity[i] + gain * p.inverse_mass[i] * p.force[i];
  } else {
    p.velocity[i] += half_dt * p.inverse_mass[i] * p.force[i];
  }
  if (settings_.dimension == 3) {
    // Eq. 2.14 applied to L_W (identical to the ω update for a sphere), then the free rotor.
    if (damped) {
      p.angular_momentum[i] = keep * p.angular_momentum[i] + gain * p.torque[i];
    } else {
      p.angular_momentum[i] += half_dt * p.torque[i];  // ApplyTorqueImpulse
    }
    RotationalState state{p.orientation[i], p.angular_momentum[i]};
    FreeRotorStep(p.inverse_principal_inertia[i].cwiseInverse(), dt, &state);
    p.orientation[i] = state.orientation_WB;
    SyncAngularVelocity(i);
  } else {
    // About z as a disk (AdvancePlanarRotation's update), α^{n+1} = α^n + Δt ω^{n+1/2}.
    if (damped) {
      p.angular_velocity[i] =
          keep * p.angular_velocity[i] + gain * p.inverse_inertia[i] * p.torque[i];
    } else {
      p.angular_velocity[i] += half_dt * p.inverse_inertia[i] * p.torque[i];
    }
    p.orientation[i] =
        (p.orientation[i] *
         Eigen::Quaterniond(Eigen::AngleAxisd(dt * p.angular_velocity[i].z(),
                                              Eigen::Vector3d::UnitZ())))
            .normalized();
  }
}

bool DemSystem::AdvanceFreeParticles() {
  return has_level_set_ ? AdvanceFreeParticlesImpl<true>() : AdvanceFreeParticlesImpl<false>();
}

template <bool kLevelSet>
bool DemSystem::AdvanceFreeParticlesImpl() {
  const int32_t n = particles_.size();
  const double dt = settings_.time_step;
  const double half_dt = 0.5 * dt;
  // Thesis eq. 2.13-2.14: v^{n+1/2} = [(1 - xi dt/2) v^{n-1/2} + dt f/m] / (1 + xi dt/2).
  const bool damped = settings_.scheme == IntegratorScheme::kCenteredDamped;
  const double half_damping = 0.5 * settings_.global_damping * dt;
  const double keep = (1.0 - half_damping) / (1.0 + half_damping);
  const double gain = dt / (1.0 + half_damping);
  Particles& p = particles_;
  bool moved_far = false;
#pragma omp parallel for schedule(static) reduction(|| : moved_far)
  for (int32_t i = 0; i < n; ++i) {
    if (!p.is_free(i)) continue;
    if (kLevelSet && p.is_level_set(i)) {
      AdvanceLevelSetBody(i, damped, keep, gain);
    } else if (damped) {
      p.velocity[i] = keep * p.velocity[i] + gain * p.inverse_mass[i] * p.force[i];
      p.angular_velocity[i] =
          keep * p.angular_velocity[i] + gain * p.inverse_inertia[i] * p.torque[i];
    } else {
      p.velocity[i] += half_dt * p.inverse_mass[i] * p.force[i];
      p.angular_velocity[i] += half_dt * p.inverse_inertia[i] * p.torque[i];
    }
    p.position[i] += dt * p.velocity[i];  // eq. 2.15
    moved_far = moved_far || list_.MovedTooFar(i, p.position[i]);
  }
  return moved_far;
}

absl::Status DemSystem::Step(bool force_rebuild) {
  const double dt = settings_.time_step;
  const bool moved_far = AdvanceFreeParticles();
  ++step_;
  time_ = static_cast<double>(step_) * dt;
  UpdateWalls();
  const bool wall_moved_far = ApplyPrescribedMotion();
  // A particle that left the domain last step is dropped by this step's rebuild; decided from
  // the positions alone, so a restarted run drops it at the same step.
  bool leaver = false;
  if (settings_.remove_particles_leaving_domain) {
    for (int32_t i = 0; i < particles_.size() && !leaver; ++i) leaver = IsLeaver(i);
  }
  if (force_rebuild || moved_far || wall_moved_far || leaver || glued_on_removed_wall_) {
    Rebuild(nullptr, nullptr);
  }
  ComputeForces(settings_.scheme == IntegratorScheme::kVelocityVerlet ? 0.5 * dt : 0.0);
  return CheckGuards();
}

double DemSystem::OutsideDomainMargin() const {
  return settings_.max_distance_outside_domain > 0.0
             ? settings_.max_distance_outside_domain
             : (settings_.box.max - settings_.box.min).norm();
}

absl::Status DemSystem::CheckGuards() const {
  const Particles& p = particles_;
  const int32_t n = p.size();
  if (first_non_finite_ < n && first_non_finite_ <= first_outside_) {
    return absl::InternalError(absl::StrCat("step ", step_, ": particle id ",
                                            p.id[first_non_finite_],
                                            " has a non-finite position, velocity or angular "
                                            "velocity"));
  }
  // With removal on, the step's rebuild has already dropped every free leaver, so what is
  // still outside here is a membrane member, and that stops the run as before.
  const int axis = first_outside_ < n ? OutsideAxis(first_outside_) : -1;
  if (axis >= 0) {
    const int32_t i = first_outside_;
    return absl::InternalError(absl::StrCat(
        "step ", step_, ": particle id ", p.id[i], " left the domain: position[", axis,
        "] = ", p.position[i][axis], " m, domain [", settings_.box.min[axis], ", ",
        settings_.box.max[axis], "] m plus margin ", OutsideDomainMargin(), " m"));
  }
  if (worst_overlap_ratio_ > settings_.max_overlap_fraction) {
    const int32_t first = list_.first_of(worst_overlap_pair_);
    const int32_t second = list_.second(worst_overlap_pair_);
    return absl::InternalError(absl::StrCat(
        "step ", step_, ": overlap between particle ids ", p.id[first], " and ", p.id[second],
        " is ", worst_overlap_ratio_, " of the smaller radius, above the limit ",
        settings_.max_overlap_fraction, " (time step too large or stiffness too low?)"));
  }
  return absl::OkStatus();
}

int32_t DemSystem::free_particle_count() const {
  int32_t count = 0;
  for (int32_t i = 0; i < particles_.size(); ++i) count += particles_.is_free(i) ? 1 : 0;
  return count;
}

double DemSystem::KineticEnergy() const {
  double energy = 0.0;
  for (int32_t i = 0; i < particles_.size(); ++i) {
    if (!particles_.is_free(i)) continue;
    energy += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm();
    if (particles_.is_level_set(i) && settings_.dimension == 3) {
      energy += 0.5 * particles_.angular_velocity[i].dot(particles_.angular_momentum[i]);
    } else {
      energy +=
          0.5 * particles_.angular_velocity[i].squaredNorm() / particles_.inverse_inertia[i];
    }
  }
  return energy;
}

Eigen::Vector3d DemSystem::AngularMomentum() const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  const Particles& p = particles_;
  for (int32_t i = 0; i < p.size(); ++i) {
    if (!p.is_free(i)) continue;
    total += p.mass[i] * p.position[i].cross(p.velocity[i]);
    total += p.is_level_set(i) && settings_.dimension == 3
                 ? p.angular_momentum[i]
                 : Eigen::Vector3d(p.angular_velocity[i] / p.inverse_inertia[i]);
  }
  return total;
}

double DemSystem::PotentialEnergy() const {
  double energy = 0.0;
  for (int32_t i = 0; i < particles_.size(); ++i) {
    if (!particles_.is_free(i)) continue;
    energy -= particles_.mass[i] * settings_.gravity.dot(particles_.position[i]);
  }
  return energy;
}

double DemSystem::ElasticEnergy() const {
  double energy = 0.0;
  const Particles& p = particles_;
  for (int32_t i = 0; i < p.size(); ++i) {
    for (int64_t pair = list_.row_begin(i); pair < list_.row_begin(i + 1); ++pair) {
      const int32_t j = list_.second(pair);
      if (has_level_set_ && (p.shape[i] & p.shape[j]) >= 0) {
        for (const LevelSetContactRecord& record : level_set_pair_records_[pair]) {
          energy += record.elastic_energy;
        }
        continue;
      }
      const double overlap =
          p.radius[i] + p.radius[j] -
          (p.position[i] - p.position[j] - list_.shift(pair)).norm();
      if (overlap <= 0.0) continue;
      const PairParameters& params = pairs_.Get(p.material[i], p.material[j]);
      energy += 0.5 * params.normal_stiffness * overlap * overlap;
      energy += 0.5 * params.tangential_stiffness *
                pair_history_[pair].tangential_displacement.squaredNorm();
    }
  }
  return energy;
}

Eigen::Vector3d DemSystem::CenterOfMass() const {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double total_mass = 0.0;
  for (int32_t i = 0; i < particles_.size(); ++i) {
    if (!particles_.is_free(i)) continue;
    weighted += particles_.mass[i] * particles_.position[i];
    total_mass += particles_.mass[i];
  }
  return total_mass > 0.0 ? Eigen::Vector3d(weighted / total_mass) : Eigen::Vector3d::Zero();
}

int64_t DemSystem::ContactCount() const {
  int64_t count = 0;
  for (uint8_t touching : pair_touching_) count += touching;
  return count;
}

double DemSystem::MaxSpeed() const {
  double speed_sq = 0.0;
  for (int32_t i = 0; i < particles_.size(); ++i) {
    if (particles_.is_free(i)) speed_sq = std::max(speed_sq, particles_.velocity[i].squaredNorm());
  }
  return std::sqrt(speed_sq);
}

Eigen::Vector3d DemSystem::WallForce(int w) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  const size_t wall_count = walls_.size();
  for (int32_t i = 0; i < particles_.size(); ++i) total -= wall_force_[i * wall_count + w];
  return total;
}

Snapshot DemSystem::MakeSnapshot(bool with_contacts) const {
  Snapshot snapshot;
  snapshot.dimension = settings_.dimension;
  snapshot.step = step_;
  snapshot.time = time_;
  snapshot.domain_min = settings_.box.min;
  snapshot.domain_max = settings_.box.max;
  for (int axis = 0; axis < 3; ++axis) snapshot.periodic[axis] = settings_.box.periodic[axis];
  const Particles& p = particles_;
  // Frames list particles by id so consecutive frames line up whatever the memory order.
  std::vector<int32_t> by_id(p.size());
  for (int32_t i = 0; i < p.size(); ++i) by_id[i] = i;
  std::sort(by_id.begin(), by_id.end(), [&](int32_t a, int32_t b) { return p.id[a] < p.id[b]; });
  ParticleFrame& frame = snapshot.particles;
  for (int32_t i : by_id) {
    frame.ids.push_back(p.id[i]);
    frame.positions.push_back(p.position[i]);
    frame.orientations.push_back(p.orientation[i]);
    frame.velocities.push_back(p.velocity[i]);
    frame.angular_velocities.push_back(p.angular_velocity[i]);
    frame.radii.push_back(p.radius[i]);
    frame.masses.push_back(p.mass[i]);
    frame.shape_ids.push_back(p.shape[i]);
    frame.material_ids.push_back(p.material[i]);
    frame.is_fixed.push_back(p.is_free(i) ? 0 : 1);
  }
  if (!with_contacts) return snapshot;
  ContactFrame& contacts = snapshot.contacts;
  auto add_contact = [&contacts](int64_t first, int64_t second, int32_t wall,
                                 const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                 const Eigen::Vector3d& force, const Eigen::Vector3d& branch) {
    const Eigen::Vector3d normal_force = force.dot(normal) * normal;
    contacts.first_ids.push_back(first);
    contacts.second_ids.push_back(second);
    contacts.wall_indices.push_back(wall);
    contacts.points.push_back(point);
    contacts.normals.push_back(normal);
    contacts.normal_forces.push_back(normal_force);
    contacts.tangential_forces.push_back(force - normal_force);
    contacts.branch_vectors.push_back(branch);
  };
  for (int32_t i = 0; i < p.size(); ++i) {
    for (int64_t pair = list_.row_begin(i); pair < list_.row_begin(i + 1); ++pair) {
      if (!pair_touching_[pair]) continue;
      const int32_t j = list_.second(pair);
      const Eigen::Vector3d separation = p.position[i] - p.position[j] - list_.shift(pair);
      if (has_level_set_ && (p.shape[i] & p.shape[j]) >= 0) {
        // One entry per contact point, with the pair's branch vector.
        for (const LevelSetContactRecord& record : level_set_pair_records_[pair]) {
          add_contact(p.id[i], p.id[j], -1, record.point, record.normal, record.force,
                      -separation);
        }
        continue;
      }
      const double distance = separation.norm();
      const Eigen::Vector3d normal = separation / distance;
      const double overlap = p.radius[i] + p.radius[j] - distance;
      add_contact(p.id[i], p.id[j], -1, p.position[i] - (p.radius[i] - 0.5 * overlap) * normal,
                  normal, pair_force_[pair], -separation);
    }
  }
  const size_t wall_count = walls_.size();
  for (int32_t i = 0; i < p.size(); ++i) {
    for (size_t w = 0; w < wall_count; ++w) {
      if (has_level_set_ && p.is_level_set(i)) {
        for (const LevelSetContactRecord& record : level_set_wall_records_[i * wall_count + w]) {
          add_contact(p.id[i], -1, static_cast<int32_t>(w), record.point, record.normal,
                      record.force, record.point - p.position[i]);
        }
        continue;
      }
      const Eigen::Vector3d& force = wall_force_[i * wall_count + w];
      if (force.isZero(0.0)) continue;
      const WallProximity proximity = walls_[w].geometry.Proximity(p.position[i]);
      add_contact(p.id[i], -1, static_cast<int32_t>(w), proximity.wall_point, proximity.normal,
                  force, proximity.wall_point - p.position[i]);
    }
  }
  return snapshot;
}

}  // namespace granular
