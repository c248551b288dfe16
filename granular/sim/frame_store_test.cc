// FrameStore keeps frames byte-exact in memory, in a spool and behind a loader; a spool
// resumed from a checkpoint's record is cut back to it, and a spool that cannot hold what the
// record says is refused by name.
#include "granular/sim/frame_store.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace granular {
namespace {

std::string TempPath(const std::string& name) {
  return std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
}

// A frame whose every array differs with `k`, contacts included.
Snapshot Frame(int k) {
  Snapshot s;
  s.step = 100 * k;
  s.time = 0.1 * k + 1.0 / 3.0;
  s.domain_max = Eigen::Vector3d(1.0, 2.0, 3.0 + k);
  s.periodic[1] = k % 2 == 1;
  for (int i = 0; i <= k; ++i) {
    s.particles.ids.push_back(i);
    s.particles.positions.emplace_back(i / 7.0, k / 3.0, 1e-300 * i);
    s.particles.orientations.push_back(Eigen::Quaterniond(1.0, 0.0, 0.0, 0.0));
    s.particles.velocities.emplace_back(-i, 0.5, k);
    s.particles.angular_velocities.emplace_back(0.0, i, 0.0);
    s.particles.radii.push_back(5e-4 + i * 1e-6);
    s.particles.masses.push_back(1e-6);
    s.particles.shape_ids.push_back(-1);
    s.particles.material_ids.push_back(0);
    s.particles.is_fixed.push_back(i == 0 ? 1 : 0);
  }
  s.contacts.first_ids = {k};
  s.contacts.second_ids = {-1};
  s.contacts.wall_indices = {2};
  s.contacts.points = {Eigen::Vector3d(0.0, 0.0, k)};
  s.contacts.normals = {Eigen::Vector3d::UnitZ()};
  s.contacts.normal_forces = {Eigen::Vector3d(0.0, 0.0, 1.0 / (k + 3.0))};
  s.contacts.tangential_forces = {Eigen::Vector3d(1e-9, 0.0, 0.0)};
  s.contacts.branch_vectors = {Eigen::Vector3d(0.0, 0.0, -5e-4)};
  return s;
}

std::vector<char> Bytes(const Snapshot& s) {
  ByteWriter out;
  PutSnapshot(s, out);
  return out.bytes();
}

void ExpectFrames(const FrameStore& store, const std::vector<int>& ks) {
  ASSERT_EQ(store.size(), static_cast<int64_t>(ks.size()));
  for (size_t i = 0; i < ks.size(); ++i) {
    const absl::StatusOr<Snapshot> frame = store.Read(i);
    ASSERT_TRUE(frame.ok()) << frame.status();
    EXPECT_EQ(Bytes(*frame), Bytes(Frame(ks[i]))) << "frame " << i;
    EXPECT_EQ(store.stamps()[i].step, Frame(ks[i]).step);
    EXPECT_EQ(store.stamps()[i].time, Frame(ks[i]).time);
  }
  int64_t visited = 0;
  ASSERT_TRUE(store
                  .ForEachFrom(1,
                               [&](const Snapshot& frame) {
                                 EXPECT_EQ(Bytes(frame), Bytes(Frame(ks[1 + visited])));
                                 ++visited;
                                 return absl::OkStatus();
                               })
                  .ok());
  EXPECT_EQ(visited, static_cast<int64_t>(ks.size()) - 1);
}

TEST(FrameStoreTest, MemoryAndSpoolGiveTheFramesBack) {
  FrameStore memory;
  absl::StatusOr<FrameStore> spool = FrameStore::CreateSpool(TempPath("plain.frames"), false);
  ASSERT_TRUE(spool.ok()) << spool.status();
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(memory.Append(Frame(k)).ok());
    ASSERT_TRUE(spool->Append(Frame(k)).ok());
  }
  ExpectFrames(memory, {0, 1, 2, 3});
  ExpectFrames(*spool, {0, 1, 2, 3});
  EXPECT_EQ(spool->where(), TempPath("plain.frames"));
  EXPECT_TRUE(std::filesystem::exists(TempPath("plain.frames")));
  const absl::StatusOr<Snapshot> last = spool->ReadLast();
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(Bytes(*last), Bytes(Frame(3)));
  // Frame times 1/3 + 0.1 k: the first at or after 0.5 s is k = 2.
  EXPECT_EQ(memory.FirstAtOrAfter(0.5), 2);
  EXPECT_EQ(memory.FirstAtOrAfter(10.0), 4);
  EXPECT_EQ(memory.FirstAtOrAfter(-1.0), 0);
  EXPECT_EQ(spool->Read(4).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(FrameStore().ReadLast().status().code(), absl::StatusCode::kFailedPrecondition);
  // Only a spool has a place a checkpoint can point at.
  ByteWriter out;
  EXPECT_EQ(memory.PutCheckpoint(out).code(), absl::StatusCode::kFailedPrecondition);
}

TEST(FrameStoreTest, AnonymousSpoolLeavesNoFile) {
  {
    absl::StatusOr<FrameStore> spool = FrameStore::CreateSpool(TempPath("anon.frames"), true);
    ASSERT_TRUE(spool.ok()) << spool.status();
    EXPECT_FALSE(std::filesystem::exists(TempPath("anon.frames")));
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(spool->Append(Frame(k)).ok());
    ExpectFrames(*spool, {0, 1, 2});
  }
  EXPECT_FALSE(std::filesystem::exists(TempPath("anon.frames")));
}

TEST(FrameStoreTest, ResumedSpoolIsCutBackToTheCheckpoint) {
  const std::string path = TempPath("resume.frames");
  ByteWriter checkpoint;
  {
    absl::StatusOr<FrameStore> spool = FrameStore::CreateSpool(path, false);
    ASSERT_TRUE(spool.ok());
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(spool->Append(Frame(k)).ok());
    ASSERT_TRUE(spool->PutCheckpoint(checkpoint).ok());
    // What a run killed after its checkpoint had appended.
    ASSERT_TRUE(spool->Append(Frame(7)).ok());
    ASSERT_TRUE(spool->Append(Frame(8)).ok());
  }
  const auto end_at_checkpoint =
      Bytes(Frame(0)).size() + Bytes(Frame(1)).size() + Bytes(Frame(2)).size();
  ASSERT_GT(std::filesystem::file_size(path), end_at_checkpoint);
  ByteReader in(checkpoint.bytes());
  absl::StatusOr<FrameStore> resumed = FrameStore::ResumeSpool(in, path);
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  EXPECT_TRUE(in.at_end());
  EXPECT_EQ(std::filesystem::file_size(path), end_at_checkpoint);
  ASSERT_TRUE(resumed->Append(Frame(3)).ok());
  ExpectFrames(*resumed, {0, 1, 2, 3});
}

TEST(FrameStoreTest, SpoolShorterThanItsCheckpointIsRefused) {
  const std::string path = TempPath("short.frames");
  ByteWriter checkpoint;
  {
    absl::StatusOr<FrameStore> spool = FrameStore::CreateSpool(path, false);
    ASSERT_TRUE(spool.ok());
    for (int k = 0; k < 2; ++k) ASSERT_TRUE(spool->Append(Frame(k)).ok());
    ASSERT_TRUE(spool->PutCheckpoint(checkpoint).ok());
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 1);
  {
    ByteReader in(checkpoint.bytes());
    const absl::StatusOr<FrameStore> resumed = FrameStore::ResumeSpool(in, path);
    ASSERT_EQ(resumed.status().code(), absl::StatusCode::kDataLoss);
    EXPECT_NE(resumed.status().message().find(path), std::string::npos);
    EXPECT_NE(resumed.status().message().find("2 frames need"), std::string::npos)
        << resumed.status().message();
  }
  std::filesystem::remove(path);
  ByteReader in(checkpoint.bytes());
  const absl::StatusOr<FrameStore> missing = FrameStore::ResumeSpool(in, path);
  ASSERT_EQ(missing.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(missing.status().message().find("cannot be opened"), std::string::npos)
      << missing.status().message();
}

TEST(FrameStoreTest, CorruptSpoolFrameIsReportedNotReturned) {
  const std::string path = TempPath("corrupt.frames");
  absl::StatusOr<FrameStore> spool = FrameStore::CreateSpool(path, false);
  ASSERT_TRUE(spool.ok());
  for (int k = 0; k < 2; ++k) ASSERT_TRUE(spool->Append(Frame(k)).ok());
  {
    // Overwrite the second frame's step (its bytes 4-11: after the int dimension).
    std::fstream file(path, std::ios::binary | std::ios::in | std::ios::out);
    file.seekp(static_cast<std::streamoff>(Bytes(Frame(0)).size()) + 4);
    file.write("\xff\xff\xff\xff\xff\xff\xff\xff", 8);
  }
  EXPECT_TRUE(spool->Read(0).ok());
  const absl::StatusOr<Snapshot> bad = spool->Read(1);
  ASSERT_EQ(bad.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(bad.status().message().find("frame 1 is corrupt"), std::string::npos);
}

TEST(FrameStoreTest, LoaderReadsOnDemandAndTakesNoAppends) {
  int loads = 0;
  FrameStore store = FrameStore::FromLoader(
      {{0, Frame(0).time}, {100, Frame(1).time}}, [&loads](int64_t index) {
        ++loads;
        return absl::StatusOr<Snapshot>(Frame(static_cast<int>(index)));
      });
  EXPECT_EQ(loads, 0);
  ExpectFrames(store, {0, 1});
  EXPECT_EQ(loads, 3);  // two reads, then one visit from frame 1
  EXPECT_EQ(store.where(), "loader");
  EXPECT_EQ(store.Append(Frame(2)).code(), absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace granular
