// Smoke test of the CLI: write a one-frame run with RunWriter, run granular_analyze on it and
// check the printed table. The frame is the hydrostatic set of stress_test: six contacts
// along ±x, ±y, ±z carrying F at spacing l in a domain of volume V, so P = 2 F l / V.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "granular/io/hdf5_writer.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(GranularAnalyzeTest, StressOfHydrostaticFrame) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string run = dir + "/run.h5";
  Snapshot snapshot;
  snapshot.domain_min = Eigen::Vector3d::Constant(-1e-3);
  snapshot.domain_max = Eigen::Vector3d::Constant(1e-3);  // V = 8e-9 m^3
  snapshot.particles.ids = {0};
  snapshot.particles.positions = {Eigen::Vector3d::Zero()};
  snapshot.particles.orientations = {Eigen::Quaterniond::Identity()};
  snapshot.particles.velocities = {Eigen::Vector3d::Zero()};
  snapshot.particles.angular_velocities = {Eigen::Vector3d::Zero()};
  snapshot.particles.radii = {0.5e-3};
  snapshot.particles.masses = {1e-6};
  snapshot.particles.shape_ids = {-1};
  snapshot.particles.material_ids = {0};
  snapshot.particles.is_fixed = {0};
  constexpr double kForce = 1e-3, kSpacing = 1e-3;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d e = sign * Eigen::Vector3d::Unit(axis);
      ContactFrame& c = snapshot.contacts;
      c.first_ids.push_back(0);
      c.second_ids.push_back(-1);
      c.wall_indices.push_back(static_cast<int32_t>(c.size()));
      c.points.push_back(0.5 * kSpacing * e);
      c.normals.push_back(-e);
      c.normal_forces.push_back(-kForce * e);
      c.tangential_forces.push_back(Eigen::Vector3d::Zero());
      c.branch_vectors.push_back(kSpacing * e);
    }
  }
  RunMetadata metadata;
  metadata.study_name = "granular_analyze_test";
  absl::StatusOr<RunWriter> writer = RunWriter::Create(run, metadata);
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE(writer->AppendFrame(snapshot).ok());
  ASSERT_TRUE(writer->Finish().ok());

  const std::string csv = dir + "/stress.csv";
  const std::string command = absl::StrCat("analysis/granular_analyze stress ", run,
                                           " --csv=", csv, " > ", dir, "/stdout.txt");
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadAll(dir + "/stdout.txt");
  const std::string table = ReadAll(csv);
  // P = 2 F l / V = 2e-6 / 8e-9 = 250 Pa; τ = 0; μ = 0.
  EXPECT_NE(table.find("frame,time_s,contacts,P_Pa"), std::string::npos) << table;
  const std::vector<std::string> lines = absl::StrSplit(table, '\n');
  ASSERT_GE(lines.size(), 2u) << table;
  const std::vector<std::string> fields = absl::StrSplit(lines[1], ',');
  ASSERT_EQ(fields.size(), 12u) << table;
  EXPECT_EQ(fields[2], "6");
  EXPECT_NEAR(std::stod(fields[3]), 250.0, 1e-12 * 250.0);  // round-off of 6 terms
  EXPECT_NEAR(std::stod(fields[4]), 0.0, 1e-12 * 250.0);
}

}  // namespace
}  // namespace granular
