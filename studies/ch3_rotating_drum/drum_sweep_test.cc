#include "studies/ch3_rotating_drum/drum_sweep.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "analysis/table/table.h"
#include "google/protobuf/text_format.h"
#include "granular/io/hdf5_writer.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

// A member whose dense-layer points lie on μ = μ_s + b I exactly and whose creep points lie on
// μ = a + c δθ, with I(z) = I_top exp(−z / λ) (the thesis's exponential velocity profile gives
// an exponential I). Rows every d̄ from z = −2 (above the surface) to 30.
DrumSweepMember SyntheticMember(const std::string& label, double speed, double z_th, double h_f,
                                double mu_s, double b, double a, double c) {
  DrumSweepMember m;
  m.label = label;
  m.case_label = DrumSweepCaseLabel(label);
  const double z_surf = 1.0, z_3 = 24.0;
  m.scalars = {{"paper_speed_deg_per_s", speed}, {"layers_found", 1.0},
               {"z_surf_diameters", z_surf},     {"z_th_diameters", z_th},
               {"z_3_diameters", z_3},           {"h_f_diameters", h_f},
               {"inertial_number_at_zth", 0.2 * std::exp(-z_th / 3.0)},
               {"inertial_number_at_z2", 0.2 * std::exp(-(z_surf + h_f) / 3.0)}};
  for (int k = -2; k <= 30; ++k) {
    DrumProfileRow row;
    row.z_over_d = k;
    const double i = 0.2 * std::exp(-k / 3.0);
    row.inertial_number = i;
    const double delta_theta = k <= z_th ? 1.0 : 1.0 + 0.8 * (k - z_th);
    row.delta_theta_deg = delta_theta;
    row.friction_ratio = k <= z_th ? mu_s + b * i : a + c * delta_theta;
    if (k < z_surf) row.friction_ratio = 5.0;  // dilute boxes above the surface: must be left out
    m.profile.push_back(row);
  }
  return m;
}

TEST(DrumSweepTest, CaseLabelDropsOnlyTheSpeedAndTheSeed) {
  const std::pair<const char*, const char*> stem_and_case[] = {
      {"drum_periodic_w33.69_ci", "drum_periodic_ci"},
      {"drum_w21_mu0.4_w02.59_lite", "drum_w21_mu0.4_lite"},
      {"drum_w10_mu0.4_w67.38", "drum_w10_mu0.4"},
      {"column_collapse", "column_collapse"},
      {"drum_w21_mu0.4_mur0.05_w02.59_lite", "drum_w21_mu0.4_mur0.05_lite"},
      {"drum_w10_mu0.4_w67.", "drum_w10_mu0.4_w67."},  // no fraction: not a speed
      {"drum_periodic_w67.38_lite_seed2", "drum_periodic_lite"},
      {"drum_periodic_w67.38_seed12_lite", "drum_periodic_lite"},
      {"drum_periodic_w67.38_lite_seed", "drum_periodic_lite_seed"},  // no digits: not a seed
      {"drum_periodic_w67.38_lite_seedless", "drum_periodic_lite_seedless"},
      {"drum_w21_mu0.2_w05.73_lite_fill2", "drum_w21_mu0.2_lite"},
      {"drum_w21_mu0.2_w05.73_fill3_lite_seed2", "drum_w21_mu0.2_lite_seed2"},  // the first only
      {"drum_w21_mu0.2_w05.73_lite_fill", "drum_w21_mu0.2_lite_fill"},
      {"drum_w21_mu0.2_w05.73_lite_filled", "drum_w21_mu0.2_lite_filled"}};
  for (const auto& [stem, case_label] : stem_and_case) {
    EXPECT_EQ(DrumSweepCaseLabel(stem), case_label) << stem;
  }
}

TEST(DrumSweepTest, SeedsOfOneFieldGiveItsMeanAndSampleSpread) {
  // Three seeds of the 67.38 °/s field and one run of the 33.69 °/s field of the same case.
  std::vector<DrumSweepMember> members;
  const double angles[] = {27.0, 28.0, 30.0}, i_th[] = {1e-3, 1e-2, 1e-1};
  const double steady_creep[] = {1.5, 2.0, 0.0};  // the third seed: no layer at z_th
  for (int k = 0; k < 3; ++k) {
    DrumSweepMember m = SyntheticMember(absl::StrCat("drum_periodic_w67.38_lite_seed", k + 1),
                                        67.38, 8.0, 6.0, 0.41, 0.86, 0.6, -0.01 * (k + 1));
    m.seed = k + 1;
    m.scalars["surface_angle_deg"] = angles[k];
    m.scalars["inertial_number_at_zth"] = i_th[k];
    m.scalars["steady_creep_thickness_diameters"] = steady_creep[k];
    members.push_back(m);
  }
  DrumSweepMember other = SyntheticMember("drum_periodic_w33.69_lite", 33.69, 8.0, 6.0, 0.41,
                                          0.86, 0.6, -0.01);
  other.seed = 1;
  other.scalars["surface_angle_deg"] = 25.0;
  members.insert(members.begin() + 1, other);
  absl::StatusOr<DrumSweepAnalysis> sweep = AnalyseDrumSweep(members);
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  ASSERT_EQ(sweep->case_labels.size(), 1u);
  ASSERT_EQ(sweep->fields.size(), 2u);
  EXPECT_EQ(sweep->scalars.at("fields"), 2.0);
  EXPECT_EQ(sweep->scalars.at("fields_with_several_members"), 1.0);
  const DrumSweepField& seeds = sweep->fields[0];
  EXPECT_EQ(seeds.paper_speed_deg_per_s, 67.38);
  EXPECT_EQ(seeds.members, (std::vector<int>{0, 2, 3}));
  // 27, 28, 30: mean 85/3; squares (4/3)² + (1/3)² + (5/3)² = 42/9 over n − 1 = 2.
  const DrumSweepSpread& angle = seeds.spread.at("surface_angle_deg");
  EXPECT_EQ(angle.members, 3);
  EXPECT_NEAR(angle.mean, 85.0 / 3.0, 1e-12);
  ASSERT_TRUE(angle.sd.has_value());
  EXPECT_NEAR(*angle.sd, std::sqrt(42.0 / 18.0), 1e-12);
  // log10 I_th from the plain inertial numbers: −3, −2, −1.
  const DrumSweepSpread& log_i = seeds.spread.at("log10_inertial_number_at_zth");
  EXPECT_NEAR(log_i.mean, -2.0, 1e-12);
  EXPECT_NEAR(*log_i.sd, 1.0, 1e-12);
  // The same z_th in every seed: no spread. Each seed's own creep points lie on its line,
  // c = −0.01, −0.02, −0.03.
  EXPECT_EQ(*seeds.spread.at("z_th_diameters").sd, 0.0);
  EXPECT_NEAR(seeds.spread.at("creep_mu_per_delta_theta_deg").mean, -0.02, 1e-12);
  EXPECT_NEAR(*seeds.spread.at("creep_mu_per_delta_theta_deg").sd, 0.01, 1e-12);
  // The steady-creep layer: 1.5, 2, 0 d̄, mean 7/6; squares (1/3)² + (5/6)² + (7/6)² = 78/36.
  const DrumSweepSpread& layer = seeds.spread.at("steady_creep_thickness_diameters");
  EXPECT_EQ(layer.members, 3);
  EXPECT_NEAR(layer.mean, 7.0 / 6.0, 1e-12);
  EXPECT_NEAR(*layer.sd, std::sqrt(78.0 / 72.0), 1e-12);
  // A field with one member has a mean and no sd.
  const DrumSweepField& single = sweep->fields[1];
  EXPECT_EQ(single.members, (std::vector<int>{1}));
  EXPECT_EQ(single.spread.at("surface_angle_deg").mean, 25.0);
  EXPECT_FALSE(single.spread.at("surface_angle_deg").sd.has_value());
  EXPECT_EQ(single.spread.count("mu_s"), 0u);  // no member has it
  EXPECT_EQ(single.spread.count("steady_creep_thickness_diameters"), 0u);
  absl::StatusOr<analysis::Table> table = analysis::Table::FromCsv(sweep->fields_csv, "fields");
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ(table->row_count(), 2u);
  EXPECT_NEAR(*table->Column("surface_angle_deg_sd")->at(0), std::sqrt(42.0 / 18.0), 1e-12);
  EXPECT_FALSE(table->Column("surface_angle_deg_sd")->at(1).has_value());
  // The members table lists each member's layer; the member analysed without it has none.
  absl::StatusOr<analysis::Table> listed = analysis::Table::FromCsv(sweep->members_csv, "members");
  ASSERT_TRUE(listed.ok()) << listed.status();
  const auto layers = listed->Column("steady_creep_thickness_diameters");
  ASSERT_TRUE(layers.ok()) << layers.status();
  EXPECT_EQ(layers->at(0), 1.5);
  EXPECT_FALSE(layers->at(1).has_value());
  EXPECT_EQ(layers->at(3), 0.0);

  // The same seed twice in one field is the same run twice.
  members[3].seed = 1;
  const absl::Status twice = AnalyseDrumSweep(members).status();
  EXPECT_EQ(twice.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(twice.message().find("same seed 1"), std::string::npos) << twice.message();
}

TEST(DrumSweepTest, EachFieldNamesItsCaseInOrderOfFirstAppearance) {
  // Periodic 67.38, narrow 67.38, periodic 33.69: fields 0, 1, 2 of cases 0, 1, 0.
  const std::pair<const char*, double> runs[] = {{"drum_periodic_w67.38_lite", 67.38},
                                                 {"drum_w10_mu0.4_w67.38_lite", 67.38},
                                                 {"drum_periodic_w33.69_lite", 33.69}};
  std::vector<DrumSweepMember> members;
  for (const auto& [label, speed] : runs) {
    members.push_back(SyntheticMember(label, speed, 8.0, 6.0, 0.41, 0.86, 0.6, -0.01));
  }
  absl::StatusOr<DrumSweepAnalysis> sweep = AnalyseDrumSweep(members);
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  ASSERT_EQ(sweep->case_labels,
            (std::vector<std::string>{"drum_periodic_lite", "drum_w10_mu0.4_lite"}));
  ASSERT_EQ(sweep->fields.size(), 3u);
  absl::StatusOr<analysis::Table> table = analysis::Table::FromCsv(sweep->fields_csv, "fields");
  ASSERT_TRUE(table.ok()) << table.status();
  const int expected_case[] = {0, 1, 0};
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(sweep->fields[f].case_index, expected_case[f]) << "field " << f;
    EXPECT_EQ(sweep->case_labels[sweep->fields[f].case_index], sweep->fields[f].case_label);
    EXPECT_EQ(*table->Column("case")->at(f), expected_case[f]) << "field " << f;
  }
}

TEST(DrumSweepTest, FamilyLabelDropsOnlyTheWallFriction) {
  const std::pair<const char*, const char*> case_and_family[] = {
      {"drum_w21_mu0.2_lite", "drum_w21_lite"},
      {"drum_w21_mu0.8", "drum_w21"},
      {"drum_w21_mu0.4_mur0.05_lite", "drum_w21_mur0.05_lite"},
      {"drum_periodic_lite", "drum_periodic_lite"},
      {"drum_w21_mur0.05_lite", "drum_w21_mur0.05_lite"},  // rolling friction: not a wall friction
      {"drum_w21_mu0._lite", "drum_w21_mu0._lite"},        // no fraction
      {"drum_w21_mu0.4x_lite", "drum_w21_mu0.4x_lite"}};
  for (const auto& [case_label, family] : case_and_family) {
    EXPECT_EQ(DrumSweepFamilyLabel(case_label), family) << case_label;
  }
}

proto::Study ParseStudyText(const std::string& text) {
  proto::Study study;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &study)) << text;
  return study;
}

// The materials, sources and walls of a drum config (make_configs.py), without the rest.
constexpr char kDrumMaterials[] = R"pb(
  materials { name: "glass" }
  materials { name: "wall_glass" }
  contact {
    default_pair { sliding_friction: 0.4 }
    pairs { first: "glass" second: "wall_glass" coefficients { sliding_friction: 0.8 } }
  }
  particles { material: "wall_glass" glued_layer { wall: "mantle" } }
  particles { material: "glass" lattice {} }
)pb";

TEST(DrumSweepTest, WallFrictionIsTheFillAgainstTheMantle) {
  const std::string walls = R"pb(
    walls { name: "rear" material: "glass" plane {} }
    walls { name: "mantle" material: "wall_glass" cylinder {} })pb";
  EXPECT_EQ(DrumWallFriction(ParseStudyText(absl::StrCat(kDrumMaterials, walls))),
            std::optional<double>(0.8));
  // A periodic drum's mantle with no pair listed: the default pair, Table 3.1's 0.4.
  EXPECT_EQ(DrumWallFriction(ParseStudyText(R"pb(
              particles { material: "glass" lattice {} }
              contact { default_pair { sliding_friction: 0.4 } }
              walls { name: "mantle" material: "glass" cylinder {} })pb")),
            std::optional<double>(0.4));
  EXPECT_EQ(DrumWallFriction(ParseStudyText(absl::StrCat(
                kDrumMaterials, R"pb(walls { name: "floor" material: "wall_glass" plane {} })pb"))),
            std::nullopt);
}

TEST(DrumSweepTest, LinesInWallFrictionPerFamilyAndSpeed) {
  // W21 at 33.69 deg/s: four frictions, the 0.4 field with two seeds; h_f = 9 + 5 mu_w and
  // theta_d = 28 + 10 mu_w exactly. One W21 field at 11.23 deg/s (one friction: no series) and
  // a mu_r variant at 33.69 deg/s (its own family: not in the W21 line).
  std::vector<DrumSweepMember> members;
  const double frictions[] = {0.2, 0.4, 0.4, 0.6, 0.8};
  for (int k = 0; k < 5; ++k) {
    const double mu_w = frictions[k];
    DrumSweepMember m = SyntheticMember(
        absl::StrCat("drum_w21_mu", mu_w, "_w33.69_lite", k == 2 ? "_seed2" : ""), 33.69, 12.0,
        9.0 + 5.0 * mu_w, 0.41, 0.86, 0.6, -0.01);
    m.seed = k == 2 ? 2 : 1;
    m.wall_friction = mu_w;
    m.scalars["surface_angle_deg"] = 28.0 + 10.0 * mu_w;
    members.push_back(m);
  }
  DrumSweepMember slow =
      SyntheticMember("drum_w21_mu0.4_w11.23_lite", 11.23, 12.0, 50.0, 0.41, 0.86, 0.6, -0.01);
  slow.wall_friction = 0.4;
  members.push_back(slow);
  DrumSweepMember rolling = SyntheticMember("drum_w21_mu0.4_mur0.05_w33.69_lite", 33.69, 12.0,
                                            50.0, 0.41, 0.86, 0.6, -0.01);
  rolling.wall_friction = 0.4;
  members.push_back(rolling);
  // No config in its run file: in no series.
  DrumSweepMember unknown = SyntheticMember("drum_w21_mu0.6_w33.69_lite_seed3", 33.69, 12.0, 50.0,
                                            0.41, 0.86, 0.6, -0.01);
  unknown.seed = 3;
  members.push_back(unknown);

  absl::StatusOr<DrumSweepAnalysis> sweep = AnalyseDrumSweep(members);
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  ASSERT_EQ(sweep->friction_series.size(), 1u);
  const DrumSweepFrictionSeries& series = sweep->friction_series[0];
  EXPECT_EQ(series.family_label, "drum_w21_lite");
  EXPECT_EQ(series.paper_speed_deg_per_s, 33.69);
  EXPECT_EQ(series.members, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(series.min_wall_friction, 0.2);
  EXPECT_EQ(series.max_wall_friction, 0.8);
  const auto& s = sweep->scalars;
  EXPECT_NEAR(s.at("friction_series0_h_f_diameters_per_wall_friction"), 5.0, 1e-12);
  EXPECT_NEAR(s.at("friction_series0_h_f_diameters_per_wall_friction_error"), 0.0, 1e-12);
  EXPECT_NEAR(s.at("friction_series0_surface_angle_deg_per_wall_friction"), 10.0, 1e-12);
  EXPECT_NEAR(s.at("friction_series0_z_th_diameters_per_wall_friction"), 0.0, 1e-12);
  EXPECT_EQ(s.at("friction_series0_members"), 5.0);
  EXPECT_EQ(s.count("friction_series1_members"), 0u);
  // The members table carries each member's wall friction (empty where unknown).
  absl::StatusOr<analysis::Table> table = analysis::Table::FromCsv(sweep->members_csv, "members");
  ASSERT_TRUE(table.ok()) << table.status();
  const std::vector<std::optional<double>> column = *table->Column("wall_friction");
  EXPECT_EQ(column[3], std::optional<double>(0.6));
  EXPECT_EQ(column[7], std::nullopt);
}

TEST(DrumSweepTest, PooledFitsRecoverTheLawsOfEveryMember) {
  // Three speeds of one case; the deeper z_th at higher speed adds lower-I points, so only
  // pooling covers I from ~1e-3 to 0.2.
  const std::vector<DrumSweepMember> members = {
      SyntheticMember("drum_periodic_w05.73_ci", 5.73, 8.0, 6.0, 0.41, 0.86, 0.6, -0.01),
      SyntheticMember("drum_periodic_w11.23_ci", 11.23, 11.0, 8.0, 0.41, 0.86, 0.6, -0.01),
      SyntheticMember("drum_periodic_w33.69_ci", 33.69, 15.0, 12.0, 0.41, 0.86, 0.6, -0.01)};
  absl::StatusOr<DrumSweepAnalysis> sweep = AnalyseDrumSweep(members);
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  const auto& s = sweep->scalars;
  // Points z_surf = 1 ... z_th per member: 8 + 11 + 15.
  EXPECT_EQ(s.at("mu_i_points"), 34.0);
  EXPECT_NEAR(s.at("mu_s"), 0.41, 1e-12);
  EXPECT_NEAR(s.at("mu_i_slope_b"), 0.86, 1e-10);
  EXPECT_EQ(s.at("mu_i_fit_found"), 1.0);
  EXPECT_NEAR(s.at("creep_mu_per_delta_theta_deg"), -0.01, 1e-12);
  EXPECT_NEAR(s.at("creep_mu_delta_theta_correlation"), -1.0, 1e-12);
  // z_th < z <= z_3 = 24: 16 + 13 + 9.
  EXPECT_EQ(s.at("creep_points"), 38.0);
  // h_f against log10 speed: slope from the three points (6, 8, 12).
  std::vector<double> x = {std::log10(5.73), std::log10(11.23), std::log10(33.69)};
  std::vector<double> y = {6.0, 8.0, 12.0};
  double mx = (x[0] + x[1] + x[2]) / 3, my = (y[0] + y[1] + y[2]) / 3, sxy = 0, sxx = 0;
  for (int k = 0; k < 3; ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  EXPECT_NEAR(s.at("case0_h_f_diameters_per_speed_decade"), sxy / sxx, 1e-10);
  EXPECT_GT(s.at("case0_z_th_diameters_per_speed_decade"), 0.0);
  // log10 I_th = log10 0.2 − z_th / (3 ln 10): falls with speed here (deeper z_th).
  EXPECT_LT(s.at("case0_log10_i_th_per_speed_decade"), 0.0);
  // Read at z_2 = z_surf + h_f (7, 9, 13 d̄): log10 I = log10 0.2 − z / (3 ln 10), so its slope
  // against log10 speed is the depths' slope over −3 ln 10.
  const std::vector<double> z_2 = {7.0, 9.0, 13.0};
  double mz = (z_2[0] + z_2[1] + z_2[2]) / 3, sxz = 0;
  for (int k = 0; k < 3; ++k) sxz += (x[k] - mx) * (z_2[k] - mz);
  EXPECT_NEAR(s.at("case0_log10_i_z2_per_speed_decade"), sxz / sxx / (-3.0 * std::log(10.0)),
              1e-10);
  ASSERT_EQ(sweep->case_labels.size(), 1u);
  EXPECT_EQ(sweep->case_labels[0], "drum_periodic_ci");
  absl::StatusOr<analysis::Table> table = analysis::Table::FromCsv(sweep->members_csv, "members");
  ASSERT_TRUE(table.ok());
  EXPECT_EQ(table->row_count(), 3u);
}

TEST(DrumSweepTest, RoundingInTheGridDepthsMovesNoRowAcrossALayer) {
  // z_surf = 1, z_th = 8 and z_3 = 24 are grid depths; a row read back from text can sit a
  // few ulps off them either way. Exact rows give 8 μ(I) points (z = 1 ... 8) and 16 creep
  // points (z = 9 ... 24); nudged rows must give the same.
  for (const double nudge : {+1e-12, -1e-12}) {
    DrumSweepMember m = SyntheticMember("drum_periodic_w05.73_ci", 5.73, 8.0, 6.0, 0.41, 0.86, 0.6,
                                        -0.01);
    for (DrumProfileRow& row : m.profile) row.z_over_d += nudge;
    absl::StatusOr<DrumSweepAnalysis> sweep = AnalyseDrumSweep({m});
    ASSERT_TRUE(sweep.ok()) << sweep.status();
    EXPECT_EQ(sweep->scalars.at("mu_i_points"), 8.0) << "nudge " << nudge;
    EXPECT_EQ(sweep->scalars.at("creep_points"), 16.0) << "nudge " << nudge;
  }
}

TEST(DrumSweepTest, MembersWithoutLayersAreListedButGiveNoPoints) {
  DrumSweepMember flat =
      SyntheticMember("drum_w10_mu0.4_w02.59_ci", 2.59, 8.0, 6.0, 0.4, 1, 0.6, 0);
  flat.scalars["layers_found"] = 0.0;
  DrumSweepMember good =
      SyntheticMember("drum_w10_mu0.4_w05.73_ci", 5.73, 8.0, 6.0, 0.4, 1, 0.6, 0);
  absl::StatusOr<DrumSweepAnalysis> sweep = AnalyseDrumSweep({flat, good});
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  EXPECT_EQ(sweep->scalars.at("members_with_layers"), 1.0);
  EXPECT_EQ(sweep->scalars.at("mu_i_points"), 8.0);
  // One speed with layers: no slope against speed.
  EXPECT_EQ(sweep->scalars.count("case0_h_f_diameters_per_speed_decade"), 0u);
}

TEST(DrumSweepTest, RejectsNoMembersAndDuplicates) {
  EXPECT_FALSE(AnalyseDrumSweep({}).ok());
  const DrumSweepMember m = SyntheticMember("drum_periodic_w05.73_ci", 5.73, 8, 6, 0.4, 1, 0.6, 0);
  const absl::Status twice = AnalyseDrumSweep({m, m}).status();
  EXPECT_EQ(twice.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(twice.message().find("drum_periodic_w05.73_ci"), std::string::npos) << twice;
  DrumSweepMember no_speed = m;
  no_speed.scalars.erase("paper_speed_deg_per_s");
  const absl::Status speed = AnalyseDrumSweep({no_speed}).status();
  EXPECT_EQ(speed.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(speed.message().find("paper_speed_deg_per_s"), std::string::npos) << speed;
}

TEST(DrumSweepTest, ParsesTheStudyProfileTableAndNamesBadRows) {
  const std::string csv =
      "z_over_d,speed_over_sqrt_gd,delta_theta_deg,inertial_number,friction_ratio\n"
      "-1,0.5,,,\n0,0.4,2.5,0.1,0.45\n1,0.3,3,0.05,0.43\n";
  absl::StatusOr<std::vector<DrumProfileRow>> rows = ParseDrumProfiles(csv, "p.csv");
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_FALSE((*rows)[0].friction_ratio.has_value());
  EXPECT_EQ(*(*rows)[2].inertial_number, 0.05);
  const absl::Status missing =
      ParseDrumProfiles("z_over_d,inertial_number\n0,1\n", "p.csv").status();
  EXPECT_NE(missing.message().find("friction_ratio"), std::string::npos) << missing;
  const absl::Status order = ParseDrumProfiles(
      "z_over_d,inertial_number,friction_ratio,delta_theta_deg\n1,,,\n0,,,\n", "p.csv").status();
  EXPECT_NE(order.message().find("p.csv:3"), std::string::npos) << order;
}

TEST(DrumSweepTest, LoadsARunFileAndItsProfileTable) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string run = dir + "/drum_periodic_w11.23_ci.h5";
  RunMetadata metadata;
  metadata.study_name = "ch3_rotating_drum";
  metadata.seed = 7;
  absl::StatusOr<RunWriter> writer = RunWriter::Create(run, metadata);
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE(
      writer->WriteScalarResults({{"paper_speed_deg_per_s", 11.23}, {"z_th_diameters", 9}}).ok());
  ASSERT_TRUE(writer->Finish().ok());
  // No profile table yet: the error names it.
  const absl::Status no_table = LoadDrumSweepMember(run).status();
  EXPECT_EQ(no_table.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(no_table.message().find("drum_periodic_w11.23_ci.profiles.csv"), std::string::npos);
  std::ofstream(dir + "/drum_periodic_w11.23_ci.profiles.csv")
      << "z_over_d,inertial_number,friction_ratio,delta_theta_deg\n0,0.1,0.45,2\n";
  absl::StatusOr<DrumSweepMember> member = LoadDrumSweepMember(run);
  ASSERT_TRUE(member.ok()) << member.status();
  EXPECT_EQ(member->label, "drum_periodic_w11.23_ci");
  EXPECT_EQ(member->case_label, "drum_periodic_ci");
  EXPECT_EQ(member->scalars.at("z_th_diameters"), 9.0);
  EXPECT_EQ(member->profile.size(), 1u);
  EXPECT_EQ(member->seed, std::optional<uint64_t>(7));
  EXPECT_EQ(member->wall_friction, std::nullopt);  // no config kept in this run file
  EXPECT_FALSE(LoadDrumSweepMember(dir + "/x.csv").ok());
}

TEST(DrumSweepTest, ReadsTheWallFrictionFromTheRunsConfig) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string config_path =
      std::string(std::getenv("TEST_SRCDIR")) +
      "/granular/studies/ch3_rotating_drum/configs/drum_w21_mu0.6_w33.69_ci.pbtxt";
  std::ifstream config_file(config_path);
  ASSERT_TRUE(config_file) << config_path;
  const std::string config_text((std::istreambuf_iterator<char>(config_file)),
                                std::istreambuf_iterator<char>());
  auto write_run = [&](const std::string& stem, const std::string& text) {
    RunMetadata metadata;
    metadata.study_name = "ch3_rotating_drum";
    metadata.config_text = text;
    absl::StatusOr<RunWriter> writer = RunWriter::Create(dir + "/" + stem + ".h5", metadata);
    ASSERT_TRUE(writer.ok()) << writer.status();
    ASSERT_TRUE(writer->WriteScalarResults({{"paper_speed_deg_per_s", 33.69}}).ok());
    ASSERT_TRUE(writer->Finish().ok());
    std::ofstream(dir + "/" + stem + ".profiles.csv")
        << "z_over_d,inertial_number,friction_ratio,delta_theta_deg\n0,0.1,0.45,2\n";
  };
  write_run("drum_w21_mu0.6_w33.69_ci", config_text);
  absl::StatusOr<DrumSweepMember> member =
      LoadDrumSweepMember(dir + "/drum_w21_mu0.6_w33.69_ci.h5");
  ASSERT_TRUE(member.ok()) << member.status();
  EXPECT_EQ(member->wall_friction, std::optional<double>(0.6));
  // A config that does not parse is an error naming the run, not a member without μ_w.
  write_run("broken", "walls { no_such_field: 1 }");
  const absl::Status broken = LoadDrumSweepMember(dir + "/broken.h5").status();
  EXPECT_EQ(broken.code(), absl::StatusCode::kInvalidArgument) << broken;
  EXPECT_NE(broken.message().find("broken.h5"), std::string::npos) << broken;
}

}  // namespace
}  // namespace granular
