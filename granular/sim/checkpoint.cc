#include "granular/sim/checkpoint.h"

#include <fstream>
#include <iterator>

#include "absl/strings/str_cat.h"
#include "granular/io/atomic_file.h"

namespace granular {
namespace {

// Version 2 appended the membranes' bond shear springs; version 3 the runner's stage start times
// and end reasons; version 4 replaced the frames by where their spool ends (FrameStore).
constexpr char kMagic[8] = {'G', 'R', 'N', 'C', 'K', 'P', 'T', '4'};

void PutRecordLists(const std::vector<std::vector<LevelSetContactRecord>>& lists,
                    ByteWriter& out) {
  out.Put<uint64_t>(lists.size());
  for (const auto& list : lists) out.PutVector(list);
}

bool GetRecordLists(ByteReader& in, std::vector<std::vector<LevelSetContactRecord>>& lists) {
  uint64_t count = 0;
  if (!in.Get(count)) return false;
  lists.assign(count, {});
  for (auto& list : lists) {
    if (!in.GetVector(list)) return false;
  }
  return true;
}

}  // namespace

void PutSystemState(const SystemState& state, ByteWriter& out) {
  out.Put(state.step);
  out.Put(state.time);
  const Particles& p = state.particles;
  out.PutVector(p.id);
  out.PutVector(p.position);
  out.PutVector(p.velocity);
  out.PutVector(p.angular_velocity);
  out.PutVector(p.force);
  out.PutVector(p.torque);
  out.PutVector(p.radius);
  out.PutVector(p.mass);
  out.PutVector(p.inverse_mass);
  out.PutVector(p.inverse_inertia);
  out.PutVector(p.material);
  out.PutVector(p.motion_group);
  out.PutVector(p.reference_position);
  out.PutVector(state.wall_active);
  out.PutVector(state.pair_histories);
  out.PutVector(state.wall_histories);
  out.PutVector(p.shape);
  out.PutVector(p.orientation);
  out.PutVector(p.inverse_principal_inertia);
  out.PutVector(p.angular_momentum);
  std::vector<std::pair<int64_t, int64_t>> record_keys;
  std::vector<std::vector<LevelSetContactRecord>> record_lists;
  for (const auto& [key, list] : state.level_set_pair_records) {
    record_keys.push_back(key);
    record_lists.push_back(list);
  }
  out.PutVector(record_keys);
  PutRecordLists(record_lists, out);
  PutRecordLists(state.level_set_wall_records, out);
  out.Put<uint64_t>(state.membrane_shear_displacements.size());
  for (const auto& springs : state.membrane_shear_displacements) out.PutVector(springs);
}

bool GetSystemState(ByteReader& in, SystemState& state) {
  Particles& p = state.particles;
  const bool ok = in.Get(state.step) && in.Get(state.time) && in.GetVector(p.id) &&
         in.GetVector(p.position) && in.GetVector(p.velocity) &&
         in.GetVector(p.angular_velocity) && in.GetVector(p.force) && in.GetVector(p.torque) &&
         in.GetVector(p.radius) && in.GetVector(p.mass) && in.GetVector(p.inverse_mass) &&
         in.GetVector(p.inverse_inertia) && in.GetVector(p.material) &&
         in.GetVector(p.motion_group) && in.GetVector(p.reference_position) &&
         in.GetVector(state.wall_active) && in.GetVector(state.pair_histories) &&
         in.GetVector(state.wall_histories);
  std::vector<std::pair<int64_t, int64_t>> record_keys;
  std::vector<std::vector<LevelSetContactRecord>> record_lists;
  if (!ok || !in.GetVector(p.shape) || !in.GetVector(p.orientation) ||
      !in.GetVector(p.inverse_principal_inertia) || !in.GetVector(p.angular_momentum) ||
      !in.GetVector(record_keys) || !GetRecordLists(in, record_lists) ||
      record_keys.size() != record_lists.size() ||
      !GetRecordLists(in, state.level_set_wall_records)) {
    return false;
  }
  uint64_t membrane_count = 0;
  if (!in.Get(membrane_count)) return false;
  state.membrane_shear_displacements.assign(membrane_count, {});
  for (auto& springs : state.membrane_shear_displacements) {
    if (!in.GetVector(springs)) return false;
  }
  state.level_set_pair_records.clear();
  for (size_t k = 0; k < record_keys.size(); ++k) {
    state.level_set_pair_records.emplace_back(record_keys[k], std::move(record_lists[k]));
  }
  return true;
}

void PutSnapshot(const Snapshot& s, ByteWriter& out) {
  out.Put(s.dimension);
  out.Put(s.step);
  out.Put(s.time);
  out.Put(s.domain_min);
  out.Put(s.domain_max);
  for (bool flag : s.periodic) out.Put<uint8_t>(flag ? 1 : 0);
  const ParticleFrame& p = s.particles;
  out.PutVector(p.ids);
  out.PutVector(p.positions);
  out.PutVector(p.orientations);
  out.PutVector(p.velocities);
  out.PutVector(p.angular_velocities);
  out.PutVector(p.radii);
  out.PutVector(p.masses);
  out.PutVector(p.shape_ids);
  out.PutVector(p.material_ids);
  out.PutVector(p.is_fixed);
  const ContactFrame& c = s.contacts;
  out.PutVector(c.first_ids);
  out.PutVector(c.second_ids);
  out.PutVector(c.wall_indices);
  out.PutVector(c.points);
  out.PutVector(c.normals);
  out.PutVector(c.normal_forces);
  out.PutVector(c.tangential_forces);
  out.PutVector(c.branch_vectors);
}

bool GetSnapshot(ByteReader& in, Snapshot& s) {
  bool ok = in.Get(s.dimension) && in.Get(s.step) && in.Get(s.time) && in.Get(s.domain_min) &&
            in.Get(s.domain_max);
  for (bool& flag : s.periodic) {
    uint8_t value = 0;
    ok = ok && in.Get(value);
    flag = value != 0;
  }
  ParticleFrame& p = s.particles;
  ContactFrame& c = s.contacts;
  return ok && in.GetVector(p.ids) && in.GetVector(p.positions) &&
         in.GetVector(p.orientations) && in.GetVector(p.velocities) &&
         in.GetVector(p.angular_velocities) && in.GetVector(p.radii) && in.GetVector(p.masses) &&
         in.GetVector(p.shape_ids) && in.GetVector(p.material_ids) && in.GetVector(p.is_fixed) &&
         in.GetVector(c.first_ids) && in.GetVector(c.second_ids) &&
         in.GetVector(c.wall_indices) && in.GetVector(c.points) && in.GetVector(c.normals) &&
         in.GetVector(c.normal_forces) && in.GetVector(c.tangential_forces) &&
         in.GetVector(c.branch_vectors);
}

absl::Status WriteCheckpointFile(const std::string& path, const std::string& config_text,
                                 const std::vector<char>& payload) {
  ByteWriter header;
  header.PutString(config_text);
  const absl::Status written = WriteFileAtomically(
      path, {absl::string_view(kMagic, sizeof(kMagic)),
             absl::string_view(header.bytes().data(), header.bytes().size()),
             absl::string_view(payload.data(), payload.size())});
  if (written.ok()) return written;
  return absl::Status(written.code(), absl::StrCat("checkpoint: ", written.message()));
}

absl::StatusOr<CheckpointFile> ReadCheckpointFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("no checkpoint at '", path, "'"));
  // Read piece by piece into place: the payload (a paper-scale engine state is ~1 GB) is not
  // copied on the way.
  char magic[sizeof(kMagic)];
  if (!file.read(magic, sizeof(magic)) || !std::equal(kMagic, kMagic + sizeof(kMagic), magic)) {
    return absl::DataLossError(absl::StrCat("'", path, "' is not a granular checkpoint"));
  }
  CheckpointFile checkpoint;
  uint64_t config_size = 0;
  const std::streamoff header_end =
      static_cast<std::streamoff>(sizeof(kMagic) + sizeof(config_size));
  file.seekg(0, std::ios::end);
  const std::streamoff file_size = file.tellg();
  file.seekg(sizeof(kMagic));
  if (file_size < header_end ||
      !file.read(reinterpret_cast<char*>(&config_size), sizeof(config_size)) ||
      config_size > static_cast<uint64_t>(file_size - header_end)) {
    return absl::DataLossError(absl::StrCat("checkpoint '", path, "' is truncated"));
  }
  checkpoint.config_text.resize(config_size);
  checkpoint.payload.resize(file_size - header_end - config_size);
  if (!file.read(checkpoint.config_text.data(), config_size) ||
      !file.read(checkpoint.payload.data(), checkpoint.payload.size())) {
    return absl::DataLossError(absl::StrCat("checkpoint '", path, "' cannot be read"));
  }
  return checkpoint;
}

}  // namespace granular
