// Smoke test of the CLI: write a one-frame run with RunWriter, run granular_analyze on it and
// check the printed table. The frame is the hydrostatic set of stress_test: six contacts
// along ±x, ±y, ±z carrying F at spacing l in a domain of volume V, so P = 2 F l / V.
#include <cmath>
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

// A run file holding `frames` in order, and `config_text` as the config it ran.
void WriteRun(const std::string& run, const std::vector<Snapshot>& frames,
              const std::string& config_text = "") {
  RunMetadata metadata;
  metadata.study_name = "granular_analyze_test";
  metadata.config_text = config_text;
  absl::StatusOr<RunWriter> writer = RunWriter::Create(run, metadata);
  ASSERT_TRUE(writer.ok()) << writer.status();
  for (const Snapshot& frame : frames) ASSERT_TRUE(writer->AppendFrame(frame).ok());
  ASSERT_TRUE(writer->Finish().ok());
}

void WriteOneFrameRun(const std::string& run, const Snapshot& snapshot) {
  WriteRun(run, {snapshot});
}

// The hydrostatic frame: one particle at the origin, six contacts along ±x, ±y, ±z carrying
// kForce at branch length kSpacing, in the domain box [−1, 1] mm on every axis (V = 8e-9 m³).
constexpr double kForce = 1e-3, kSpacing = 1e-3;

Snapshot HydrostaticFrame() {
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
  return snapshot;
}

TEST(GranularAnalyzeTest, StressOfHydrostaticFrame) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string run = dir + "/run.h5";
  ASSERT_NO_FATAL_FAILURE(WriteOneFrameRun(run, HydrostaticFrame()));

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
  ASSERT_EQ(fields.size(), 13u) << table;
  EXPECT_EQ(fields[2], "6");
  EXPECT_NEAR(std::stod(fields[3]), 250.0, 1e-12 * 250.0);  // round-off of 6 terms
  EXPECT_NEAR(std::stod(fields[4]), 0.0, 1e-12 * 250.0);
  EXPECT_NEAR(std::stod(fields[12]), 8e-9, 1e-12 * 8e-9);  // V, the last column
}

// Five layers of a simple cubic packing (1 mm spheres, spacing a = 1.25 mm) between flat walls
// at x = 0 and x = 5a, periodic in y and z, in a domain box reaching 2.5 mm past both walls.
// coarse_grain over boxes that hold the wall layers: with the Voronoi container on the walls
// every cell is the cube a³, so φ = (π/6)(d/a)³ in every box; in the domain box the wall
// layers' cells stretch to its faces and those boxes read less.
constexpr double kLatticeSpacing = 1.25e-3, kLatticeDiameter = 1e-3, kLatticeMargin = 2.5e-3;
constexpr int kLatticeLayers = 5, kLatticeAcross = 8;

Snapshot WallBoundedLattice() {
  constexpr double a = kLatticeSpacing, d = kLatticeDiameter, margin = kLatticeMargin;
  constexpr int layers = kLatticeLayers, across = kLatticeAcross;
  Snapshot snapshot;
  snapshot.domain_min = Eigen::Vector3d(-margin, 0.0, 0.0);
  snapshot.domain_max = Eigen::Vector3d(layers * a + margin, across * a, across * a);
  snapshot.periodic[1] = snapshot.periodic[2] = true;
  ParticleFrame& p = snapshot.particles;
  for (int i = 0; i < layers; ++i) {
    for (int j = 0; j < across; ++j) {
      for (int k = 0; k < across; ++k) {
        p.ids.push_back(static_cast<int64_t>(p.ids.size()));
        p.positions.emplace_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
        p.orientations.push_back(Eigen::Quaterniond::Identity());
        p.velocities.push_back(Eigen::Vector3d::Zero());
        p.angular_velocities.push_back(Eigen::Vector3d::Zero());
        p.radii.push_back(0.5 * d);
        p.masses.push_back(1e-6);
        p.shape_ids.push_back(-1);
        p.material_ids.push_back(0);
        p.is_fixed.push_back(0);
      }
    }
  }
  return snapshot;
}

// The grid of the lattice tests: frame origin mid-width at y, z = 4a; x across the walls, z
// "into the bed" along world z; grid x = −2 … 2 d̄ about 2.5a, three depths.
std::string LatticeCoarseGrainCommand(const std::string& run) {
  constexpr double a = kLatticeSpacing;
  return absl::StrCat("analysis/granular_analyze coarse_grain ", run,
                      " --mean_diameter=", kLatticeDiameter, " --origin=", 2.5 * a, ",", 4 * a,
                      ",", 2 * a, " --x_axis=1,0,0 --y_axis=0,1,0",
                      " --z_axis=0,0,1 --x_first_d=-2 --x_last_d=2 --max_depth_d=2");
}

// Column `name` of a CSV table, one value per row.
std::vector<double> CsvColumn(const std::string& csv, const std::string& name) {
  const std::vector<std::string> lines = absl::StrSplit(ReadAll(csv), '\n', absl::SkipEmpty());
  std::vector<double> values;
  if (lines.empty()) return values;
  const std::vector<std::string> header = absl::StrSplit(lines[0], ',');
  size_t column = 0;
  while (column < header.size() && header[column] != name) ++column;
  if (column == header.size()) return values;
  for (size_t row = 1; row < lines.size(); ++row) {
    const std::vector<std::string> fields = absl::StrSplit(lines[row], ',');
    values.push_back(std::stod(fields[column]));
  }
  return values;
}

// The same frame in a run that stored its config, with flat walls at x = ±0.5 mm that stay put:
// without a box, σ's region is the particle space between them (V = 4e-9 m³, P = 500 Pa), not
// the domain box reaching 0.5 mm past each; --voronoi_walls=false keeps the domain box and a
// given box is taken as given.
TEST(GranularAnalyzeTest, StressWithoutABoxEndsAtTheRunsFlatWalls) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string run = dir + "/walled_stress.h5";
  const std::string config =
      "domain { min_m { x: -1e-3 y: -1e-3 z: -1e-3 } max_m { x: 1e-3 y: 1e-3 z: 1e-3 } }\n"
      "walls { name: \"left\" plane { point_m { x: -0.5e-3 } normal { x: 1 } } }\n"
      "walls { name: \"right\" plane { point_m { x: 0.5e-3 } normal { x: -1 } } }\n";
  ASSERT_NO_FATAL_FAILURE(WriteRun(run, {HydrostaticFrame()}, config));
  struct Case {
    std::string flags;
    double volume_m3;
  };
  const std::vector<Case> cases = {{"", 4e-9},
                                   {" --voronoi_walls=false", 8e-9},
                                   {" --box_center=0,0,0 --box_size=1.5e-3,2e-3,2e-3", 6e-9}};
  for (const Case& c : cases) {
    const std::string csv = dir + "/walled_stress.csv";
    const std::string command = absl::StrCat("analysis/granular_analyze stress ", run, c.flags,
                                             " --csv=", csv, " > ", dir, "/stdout.txt 2>&1");
    ASSERT_EQ(std::system(command.c_str()), 0) << ReadAll(dir + "/stdout.txt");
    const std::vector<double> pressures = CsvColumn(csv, "P_Pa");
    const std::vector<double> volumes = CsvColumn(csv, "volume_m3");
    ASSERT_EQ(pressures.size(), 1u) << ReadAll(csv);
    ASSERT_EQ(volumes.size(), 1u) << ReadAll(csv);
    EXPECT_NEAR(volumes[0], c.volume_m3, 1e-12 * c.volume_m3) << c.flags;
    // P = 2 F l / V over the six contacts, all inside each region.
    const double pressure = 2.0 * kForce * kSpacing / c.volume_m3;
    EXPECT_NEAR(pressures[0], pressure, 1e-12 * pressure) << c.flags;
  }
}

TEST(GranularAnalyzeTest, CoarseGrainVolumeFractionInAContainerOnTheWalls) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string run = dir + "/lattice.h5";
  constexpr double a = kLatticeSpacing, d = kLatticeDiameter;
  constexpr int layers = kLatticeLayers, across = kLatticeAcross;
  ASSERT_NO_FATAL_FAILURE(WriteOneFrameRun(run, WallBoundedLattice()));

  // Frame origin mid-width at y, z = 4a; x across the walls, z "into the bed" along world z.
  // Grid x = −2 … 2 d̄ about 2.5a: the outer boxes [0.125, 2.125] mm and [4.125, 6.125] mm hold
  // the wall layers (centres 0.625 and 5.625 mm).
  const std::string common = LatticeCoarseGrainCommand(run);
  const double lattice_phi = M_PI / 6.0 * std::pow(d / a, 3);
  for (const bool on_walls : {true, false}) {
    const std::string csv = dir + (on_walls ? "/walls.csv" : "/domain.csv");
    const std::string command = absl::StrCat(
        common, on_walls ? absl::StrCat(" --voronoi_min=0,0,0 --voronoi_max=", layers * a, ",",
                                        across * a, ",", across * a)
                         : std::string(),
        " --csv=", csv, " > ", dir, "/stdout.txt 2>&1");
    ASSERT_EQ(std::system(command.c_str()), 0) << ReadAll(dir + "/stdout.txt");
    const std::vector<double> xs = CsvColumn(csv, "x_m");
    const std::vector<double> phis = CsvColumn(csv, "phi");
    ASSERT_EQ(phis.size(), 5u * 3u) << ReadAll(csv);
    ASSERT_EQ(xs.size(), phis.size());
    int outer_boxes = 0;
    for (size_t row = 0; row < phis.size(); ++row) {
      const bool outer = std::abs(std::abs(xs[row]) - 2 * d) < 1e-9;
      outer_boxes += outer ? 1 : 0;
      if (on_walls || !outer) {
        EXPECT_NEAR(phis[row], lattice_phi, 1e-9)
            << "x " << xs[row] << (on_walls ? " walls" : " domain");
      } else {
        // Half the outer box's particles have a 3a-long cell: φ = lattice φ · 2 / (1 + 3).
        EXPECT_NEAR(phis[row], lattice_phi * 0.5, 1e-9) << "x " << xs[row];
      }
    }
    EXPECT_EQ(outer_boxes, 2 * 3) << "two outer columns, three depths";
  }

  // Bad corners are refused, naming the flags.
  const std::string command = absl::StrCat(common, " --voronoi_min=0,0,0 --voronoi_max=0,1,1 > ",
                                           dir, "/stdout.txt 2>&1");
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_NE(ReadAll(dir + "/stdout.txt").find("--voronoi_min / --voronoi_max"), std::string::npos)
      << ReadAll(dir + "/stdout.txt");
}

// The same lattice in a run that stored its config: a rear plane at x = 0 and a front glass at
// x = 5a turning about its own normal (as the drum's does) put the container's x faces on the
// walls without any corner given; --voronoi_walls=false, or a config that does not read as a
// Study, leave the domain box and the wall layers' boxes read half the lattice's φ.
TEST(GranularAnalyzeTest, CoarseGrainPutsTheVoronoiContainerOnTheRunsFlatWalls) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  constexpr double a = kLatticeSpacing, d = kLatticeDiameter;
  const std::string walls = absl::StrCat(
      "domain { min_m { x: ", -kLatticeMargin, " } max_m { x: ",
      kLatticeLayers * a + kLatticeMargin, " y: ", kLatticeAcross * a, " z: ", kLatticeAcross * a,
      " } periodic_y: true periodic_z: true }\n",
      "walls { name: \"rear\" plane { normal { x: 1 } } }\n",
      "walls { name: \"front\" plane { point_m { x: ", kLatticeLayers * a,
      " } normal { x: -1 } } rotation { axis { x: 1 } angular_speed_deg_per_s: 14 } }\n");
  const std::string walled_run = dir + "/walled.h5", garbled_run = dir + "/garbled.h5";
  ASSERT_NO_FATAL_FAILURE(WriteRun(walled_run, {WallBoundedLattice()}, walls));
  ASSERT_NO_FATAL_FAILURE(WriteRun(garbled_run, {WallBoundedLattice()}, "walls { plane {"));
  const double lattice_phi = M_PI / 6.0 * std::pow(d / a, 3);
  struct Case {
    std::string run, flags, says;
    bool on_walls;
  };
  const std::vector<Case> cases = {
      {walled_run, "", "faces on its stationary plane walls", true},
      {walled_run, " --voronoi_walls=false", "the run's domain box, x [-0.0025", false},
      {garbled_run, "", "does not read as a Study", false}};
  for (const Case& c : cases) {
    const std::string csv = dir + "/walled.csv";
    const std::string command = absl::StrCat(LatticeCoarseGrainCommand(c.run), c.flags,
                                             " --csv=", csv, " > ", dir, "/stdout.txt 2>&1");
    ASSERT_EQ(std::system(command.c_str()), 0) << ReadAll(dir + "/stdout.txt");
    const std::string printed = ReadAll(dir + "/stdout.txt");
    EXPECT_NE(printed.find(c.says), std::string::npos) << printed;
    const std::vector<double> xs = CsvColumn(csv, "x_m");
    const std::vector<double> phis = CsvColumn(csv, "phi");
    ASSERT_EQ(phis.size(), 5u * 3u) << ReadAll(csv);
    for (size_t row = 0; row < phis.size(); ++row) {
      const bool outer = std::abs(std::abs(xs[row]) - 2 * d) < 1e-9;
      EXPECT_NEAR(phis[row], lattice_phi * (outer && !c.on_walls ? 0.5 : 1.0), 1e-9)
          << c.run << c.flags << " x " << xs[row];
    }
    // The same space bounds σ's box volumes: a column at x = +3 d̄ (world x 5.125-7.125 mm)
    // reaches past the front wall at 6.25 mm and keeps 1.125 of its 2 mm; the one at +2 d̄
    // (4.125-6.125 mm) is whole.
    const std::string columns_csv = dir + "/columns.csv";
    const std::string columns = absl::StrCat(LatticeCoarseGrainCommand(c.run), c.flags,
                                             " --x_first_d=2 --x_last_d=3 --csv=", columns_csv,
                                             " > ", dir, "/stdout.txt 2>&1");
    ASSERT_EQ(std::system(columns.c_str()), 0) << ReadAll(dir + "/stdout.txt");
    const std::vector<double> column_xs = CsvColumn(columns_csv, "x_m");
    const std::vector<double> volumes = CsvColumn(columns_csv, "volume_m3");
    ASSERT_EQ(volumes.size(), 2u * 3u) << ReadAll(columns_csv);
    const double whole_box = 2 * d * 20 * d * 2 * d;
    for (size_t row = 0; row < volumes.size(); ++row) {
      const bool past_the_front = c.on_walls && std::abs(column_xs[row] - 3 * d) < 1e-9;
      EXPECT_NEAR(volumes[row], whole_box * (past_the_front ? 1.125 / 2.0 : 1.0),
                  1e-9 * whole_box)
          << c.run << c.flags << " x " << column_xs[row];
    }
  }
}

// The default frame axes make a right-handed frame (they once did not, and every command that
// takes a frame refused to run on them): coarse_grain with only the origin given, at the top of
// the lattice, reads the lattice's φ in its inner boxes.
TEST(GranularAnalyzeTest, CoarseGrainRunsOnTheDefaultFrameAxes) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string run = dir + "/default_axes.h5";
  constexpr double a = kLatticeSpacing, d = kLatticeDiameter;
  ASSERT_NO_FATAL_FAILURE(WriteOneFrameRun(run, WallBoundedLattice()));
  const std::string csv = dir + "/default_axes.csv";
  const std::string command = absl::StrCat(
      "analysis/granular_analyze coarse_grain ", run, " --mean_diameter=", d, " --origin=",
      2.5 * a, ",", 4 * a, ",", 6 * a, " --x_first_d=-1 --x_last_d=1 --max_depth_d=3 --csv=", csv,
      " > ", dir, "/stdout.txt 2>&1");
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadAll(dir + "/stdout.txt");
  const std::vector<double> phis = CsvColumn(csv, "phi");
  ASSERT_FALSE(phis.empty()) << ReadAll(csv);
  for (const double phi : phis) EXPECT_NEAR(phi, M_PI / 6.0 * std::pow(d / a, 3), 1e-9);
}

// Every selected frame counts once: the lattice at rest, then moving at v along y, averages to
// v/2 in every box (v with the first frame lost, v/3 with it read twice into the average).
TEST(GranularAnalyzeTest, CoarseGrainAveragesEachFrameOnce) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string run = dir + "/two_frames.h5";
  constexpr double kSpeed = 0.2;  // [m/s]
  Snapshot at_rest = WallBoundedLattice();
  Snapshot moving = at_rest;
  moving.step = 1000;
  moving.time = 0.01;
  for (Eigen::Vector3d& v : moving.particles.velocities) v = Eigen::Vector3d(0.0, kSpeed, 0.0);
  ASSERT_NO_FATAL_FAILURE(WriteRun(run, {at_rest, moving}));
  for (const std::string container : {"", " --voronoi_min=0,0,0"}) {
    const std::string csv = dir + "/two_frames.csv";
    const std::string command =
        absl::StrCat(LatticeCoarseGrainCommand(run), container, " --csv=", csv, " > ", dir,
                     "/stdout.txt 2>&1");
    ASSERT_EQ(std::system(command.c_str()), 0) << ReadAll(dir + "/stdout.txt");
    const std::vector<double> vy = CsvColumn(csv, "vy");
    ASSERT_EQ(vy.size(), 5u * 3u) << ReadAll(csv);
    for (const double value : vy) EXPECT_NEAR(value, 0.5 * kSpeed, 1e-12) << container;
  }
}

}  // namespace
}  // namespace granular
