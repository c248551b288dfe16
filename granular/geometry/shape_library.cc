#include "granular/geometry/shape_library.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "granular/common/constants.h"
#include "granular/common/rng.h"
#include "granular/common/status_macros.h"

namespace granular {
namespace {

// Ranges of the grain model, chosen so the 11 grains span 2D circularity ≈ 0.84 … 0.99 (seed
// 20240611 in shape_library_test), from well-rounded ooid-like to elongated angular grains.
constexpr double kMinElongation = 0.02, kMaxElongation = 0.22;
constexpr double kMinAngularity = 0.004, kMaxAngularity = 0.04;
constexpr double kIrregularity = 0.03;
constexpr double kAngularityDecay = 1.2;
// ±20 % seeded jitter on each amplitude so grains are not a perfect lattice in parameter space.
constexpr double kAmplitudeJitter = 0.2;
// r(θ) >= 20 % of r0 keeps the outline star-shaped with margin.
constexpr double kMinRadiusFraction = 0.2;
constexpr int kSandGrainOutlineVertices = 256;

std::vector<Bar> EdgeBars(const std::vector<Eigen::Vector3d>& vertices,
                          const std::vector<std::pair<int, int>>& edges, double radius) {
  std::vector<Bar> bars;
  for (const auto& [a, b] : edges) {
    Bar bar;
    bar.start = vertices[a];
    bar.end = vertices[b];
    bar.half_thickness = radius;
    bar.section = BarSection::kRound;
    bars.push_back(bar);
  }
  return bars;
}

absl::Status CheckFrame(const FrameParameters& parameters) {
  if (!(parameters.edge_length > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("frame edge_length must be > 0 m, got ", parameters.edge_length));
  }
  if (!(parameters.bar_radius > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("frame bar_radius must be > 0 m, got ", parameters.bar_radius));
  }
  return absl::OkStatus();
}

// Interlocking needs a neighbour's bar (radius r) to pass through a window: the window's
// inradius minus the frame's own bar radius must exceed r.
absl::Status CheckWindow(const char* frame, const char* window, double inradius, double radius) {
  if (inradius - radius > radius) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      frame, ": ", window, " window inradius ", inradius, " m minus bar radius ", radius,
      " m leaves no room for a neighbour's bar; lengthen the edges"));
}

// Regular n-gon of circumradius `circumradius` in the plane z = `z`, first vertex on +x.
std::vector<Eigen::Vector3d> RegularPolygon(int n, double circumradius, double z) {
  std::vector<Eigen::Vector3d> vertices;
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * kPi * k / n;
    vertices.emplace_back(circumradius * std::cos(angle), circumradius * std::sin(angle), z);
  }
  return vertices;
}

// Edges of a prism whose vertices are two n-gons (bottom 0..n-1, top n..2n-1).
std::vector<std::pair<int, int>> PrismEdges(int n) {
  std::vector<std::pair<int, int>> edges;
  for (int k = 0; k < n; ++k) {
    edges.emplace_back(k, (k + 1) % n);
    edges.emplace_back(n + k, n + (k + 1) % n);
    edges.emplace_back(k, n + k);
  }
  return edges;
}

}  // namespace

std::vector<FourierGrainParameters> SandGrainParameters(uint64_t seed) {
  Rng rng(seed);
  std::vector<FourierGrainParameters> grains;
  for (int i = 0; i < kNumSandGrains; ++i) {
    Rng grain_rng = rng.Fork(static_cast<uint64_t>(i));
    const double u_elongation = static_cast<double>(i) / (kNumSandGrains - 1);
    const double u_angularity = static_cast<double>((3 * i) % kNumSandGrains) / (kNumSandGrains - 1);
    FourierGrainParameters p;
    p.elongation = (kMinElongation + u_elongation * (kMaxElongation - kMinElongation)) *
                   (1.0 + kAmplitudeJitter * grain_rng.Uniform(-1.0, 1.0));
    p.irregularity = kIrregularity * (1.0 + kAmplitudeJitter * grain_rng.Uniform(-1.0, 1.0));
    p.angularity = (kMinAngularity + u_angularity * (kMaxAngularity - kMinAngularity)) *
                   (1.0 + kAmplitudeJitter * grain_rng.Uniform(-1.0, 1.0));
    p.decay = kAngularityDecay;
    p.seed = grain_rng.NextBits();
    grains.push_back(p);
  }
  return grains;
}

absl::StatusOr<std::vector<Eigen::Vector2d>> FourierGrainOutline(
    const FourierGrainParameters& parameters, double equivalent_diameter, int num_vertices) {
  if (!(equivalent_diameter > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("grain equivalent_diameter must be > 0 m, got ", equivalent_diameter));
  }
  if (num_vertices < 16) {
    return absl::InvalidArgumentError(
        absl::StrCat("grain outline needs >= 16 vertices, got ", num_vertices));
  }
  if (parameters.max_mode < 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("grain max_mode must be >= 3, got ", parameters.max_mode));
  }
  Rng rng(parameters.seed);
  std::vector<double> amplitude(parameters.max_mode + 1, 0.0), phase(parameters.max_mode + 1, 0.0);
  for (int n = 2; n <= parameters.max_mode; ++n) {
    if (n == 2) {
      amplitude[n] = parameters.elongation;
    } else if (n == 3) {
      amplitude[n] = parameters.irregularity;
    } else {
      amplitude[n] = parameters.angularity * std::pow(n / 4.0, -parameters.decay);
    }
    phase[n] = rng.Uniform(0.0, 2.0 * kPi);
  }
  std::vector<Eigen::Vector2d> outline;
  for (int v = 0; v < num_vertices; ++v) {
    const double theta = 2.0 * kPi * v / num_vertices;
    double r = 1.0;
    for (int n = 2; n <= parameters.max_mode; ++n) {
      r += amplitude[n] * std::cos(n * theta - phase[n]);
    }
    if (r < kMinRadiusFraction) {
      return absl::InvalidArgumentError(absl::StrCat(
          "grain radius falls to ", r, " r0 at θ = ", theta, ": Fourier amplitudes too large"));
    }
    outline.emplace_back(r * std::cos(theta), r * std::sin(theta));
  }
  // Area and centroid of the polygon (shoelace), then centre and scale to the target area.
  double area2 = 0.0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (int v = 0; v < num_vertices; ++v) {
    const Eigen::Vector2d& a = outline[v];
    const Eigen::Vector2d& b = outline[(v + 1) % num_vertices];
    const double cross = a.x() * b.y() - a.y() * b.x();
    area2 += cross;
    moment += cross * (a + b);
  }
  const Eigen::Vector2d centroid = moment / (3.0 * area2);
  const double target_area = kPi * 0.25 * equivalent_diameter * equivalent_diameter;
  const double scale = std::sqrt(target_area / (0.5 * area2));
  for (Eigen::Vector2d& vertex : outline) vertex = scale * (vertex - centroid);
  return outline;
}

double Circularity(const std::vector<Eigen::Vector2d>& outline) {
  double area2 = 0.0, perimeter = 0.0;
  const size_t n = outline.size();
  for (size_t v = 0; v < n; ++v) {
    const Eigen::Vector2d& a = outline[v];
    const Eigen::Vector2d& b = outline[(v + 1) % n];
    area2 += a.x() * b.y() - a.y() * b.x();
    perimeter += (b - a).norm();
  }
  return 4.0 * kPi * (0.5 * std::abs(area2)) / (perimeter * perimeter);
}

absl::StatusOr<std::vector<ShapeSource>> SandGrainSources(uint64_t seed,
                                                          double equivalent_diameter) {
  std::vector<ShapeSource> sources;
  const std::vector<FourierGrainParameters> grains = SandGrainParameters(seed);
  for (size_t i = 0; i < grains.size(); ++i) {
    ASSIGN_OR_RETURN(std::vector<Eigen::Vector2d> outline,
                     FourierGrainOutline(grains[i], equivalent_diameter,
                                         kSandGrainOutlineVertices));
    ASSIGN_OR_RETURN(ShapeSource source, Polygon(outline));
    source.name = absl::StrCat("sand_grain_", i);
    sources.push_back(std::move(source));
  }
  return sources;
}

// Interlocking (Fig. 4.1): the sheet is chain mail. The octahedron's 90° rotational symmetry puts
// the frames on a square lattice (§4), each linked to its four in-plane neighbours; in our reading
// of Fig. 4.1 a corner of each neighbour is threaded through one of its triangular face windows
// (and vice versa). Linked frames slide and tilt within the window play -- the unjammed sheet has
// little bending stiffness -- but cannot be pulled apart, since bar meets bar: the sheet resists
// tension (§4). Jamming under confinement removes the play and the sheet becomes rigid.
absl::StatusOr<ShapeSource> OctahedralFrame(const FrameParameters& parameters) {
  RETURN_IF_ERROR(CheckFrame(parameters));
  RETURN_IF_ERROR(CheckWindow("octahedral frame", "triangular face",
                              parameters.edge_length / (2.0 * std::sqrt(3.0)),
                              parameters.bar_radius));
  const double a = parameters.edge_length / std::sqrt(2.0);
  std::vector<Eigen::Vector3d> vertices = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0},
                                           {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      if (i / 2 != j / 2) edges.emplace_back(i, j);  // every pair except opposite vertices
    }
  }
  return BarUnion("octahedral_frame", EdgeBars(vertices, edges, parameters.bar_radius));
}

// Interlocking (Fig. 4.3, 4.4b): the cubical-frame sheet uses the same square chain-mail pattern
// -- an edge bar of each in-plane neighbour passes through one of the cube's square face
// windows -- so linked cubes slide and tilt freely until jammed and resist being pulled apart.
// (The thesis shows the pattern only in figures; our reading is that the larger square windows
// leave more play than the octahedron's triangles, consistent with the lower contact numbers of
// cubical-frame sheets in Fig. 4.4b.)
absl::StatusOr<ShapeSource> CubicalFrame(const FrameParameters& parameters) {
  RETURN_IF_ERROR(CheckFrame(parameters));
  const double half = 0.5 * parameters.edge_length;
  RETURN_IF_ERROR(CheckWindow("cubical frame", "square face", half, parameters.bar_radius));
  std::vector<Eigen::Vector3d> vertices;
  for (int corner = 0; corner < 8; ++corner) {
    vertices.emplace_back((corner & 1) ? half : -half, (corner & 2) ? half : -half,
                          (corner & 4) ? half : -half);
  }
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < 8; ++i) {
    for (int bit : {1, 2, 4}) {
      if (!(i & bit)) edges.emplace_back(i, i | bit);
    }
  }
  return BarUnion("cubical_frame", EdgeBars(vertices, edges, parameters.bar_radius));
}

// Interlocking (Fig. 4.3, our reading): the smallest frame with triangular windows. Tetrahedra
// cannot tile a square lattice with their faces parallel to the sheet, so in a sheet each
// frame's vertices are threaded through neighbours' windows in alternating up/down orientations
// (a triangular lattice); with four windows against the octahedron's eight, each frame holds
// fewer neighbours and the sheet keeps more play.
absl::StatusOr<ShapeSource> TetrahedralFrame(const FrameParameters& parameters) {
  RETURN_IF_ERROR(CheckFrame(parameters));
  RETURN_IF_ERROR(CheckWindow("tetrahedral frame", "triangular face",
                              parameters.edge_length / (2.0 * std::sqrt(3.0)),
                              parameters.bar_radius));
  // Alternate corners of a cube of side edge/√2, centred at the origin.
  const double c = parameters.edge_length / (2.0 * std::sqrt(2.0));
  const std::vector<Eigen::Vector3d> vertices = {{c, c, c}, {c, -c, -c}, {-c, c, -c}, {-c, -c, c}};
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  return BarUnion("tetrahedral_frame", EdgeBars(vertices, edges, parameters.bar_radius));
}

// Interlocking (Fig. 4.3, our reading): an upright triangular prism (edges all `edge_length`).
// Its three square side windows carry the square chain-mail of the cube in the sheet plane
// along three directions 120° apart (a triangular lattice of links); the triangular end windows
// face the membrane and take no neighbour.
absl::StatusOr<ShapeSource> TriangularPrismFrame(const FrameParameters& parameters) {
  RETURN_IF_ERROR(CheckFrame(parameters));
  const double e = parameters.edge_length;
  RETURN_IF_ERROR(CheckWindow("triangular prism frame", "triangular end", e / (2.0 * std::sqrt(3.0)),
                              parameters.bar_radius));
  std::vector<Eigen::Vector3d> vertices = RegularPolygon(3, e / std::sqrt(3.0), -0.5 * e);
  for (const Eigen::Vector3d& v : RegularPolygon(3, e / std::sqrt(3.0), 0.5 * e)) {
    vertices.push_back(v);
  }
  return BarUnion("triangular_prism_frame", EdgeBars(vertices, PrismEdges(3), parameters.bar_radius));
}

// Interlocking (Fig. 4.3, our reading): an upright hexagonal prism of edge `edge_length`. Six
// square side windows link six in-plane neighbours (a hexagonal lattice); the hexagonal end
// windows are the largest of the library, so a sheet of these has the most play before jamming.
absl::StatusOr<ShapeSource> HexagonalPrismFrame(const FrameParameters& parameters) {
  RETURN_IF_ERROR(CheckFrame(parameters));
  const double e = parameters.edge_length;
  RETURN_IF_ERROR(CheckWindow("hexagonal prism frame", "square side", 0.5 * e, parameters.bar_radius));
  std::vector<Eigen::Vector3d> vertices = RegularPolygon(6, e, -0.5 * e);
  for (const Eigen::Vector3d& v : RegularPolygon(6, e, 0.5 * e)) vertices.push_back(v);
  return BarUnion("hexagonal_prism_frame", EdgeBars(vertices, PrismEdges(6), parameters.bar_radius));
}

// Interlocking (Fig. 4.3, our reading): a planar square ring of side `edge_length` in the x-y
// plane -- the classic chain-mail link. In a sheet, rings lie alternately in the sheet plane and
// upright, each upright ring threaded through two flat neighbours' windows (European 4-in-1
// mail); the only frame whose links are single windows, so it bends most freely when unjammed.
absl::StatusOr<ShapeSource> SquareRing(const FrameParameters& parameters) {
  RETURN_IF_ERROR(CheckFrame(parameters));
  const double half = 0.5 * parameters.edge_length;
  RETURN_IF_ERROR(CheckWindow("square ring", "square", half, parameters.bar_radius));
  const std::vector<Eigen::Vector3d> vertices = {
      {half, half, 0}, {-half, half, 0}, {-half, -half, 0}, {half, -half, 0}};
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  return BarUnion("square_ring", EdgeBars(vertices, edges, parameters.bar_radius));
}

absl::StatusOr<ShapeSource> YadeSuperellipsoidSource() {
  ASSIGN_OR_RETURN(ShapeSource source,
                   Superellipsoid(Eigen::Vector3d(kYadeSuperellipsoidHalfExtentX,
                                                  kYadeSuperellipsoidHalfExtentY,
                                                  kYadeSuperellipsoidHalfExtentZ),
                                  kYadeSuperellipsoidEpsilon, kYadeSuperellipsoidEpsilon));
  source.name = "yade_superellipsoid";
  return source;
}

LevelSetShapeOptions YadeSuperellipsoidOptions() {
  LevelSetShapeOptions options;
  options.grid_spacing = kYadeGridSpacing;
  options.padding_cells = 1;  // 2 × 14 + 1 + 2 = 31 nodes along x, as YADE's grid
  options.num_surface_nodes = kYadeSurfaceNodes;
  options.node_method = SurfaceNodeMethod::kRays3d;  // YADE's spiral (Fibonacci) rays
  return options;
}

absl::StatusOr<LevelSetShape> YadeSuperellipsoidShape() {
  ASSIGN_OR_RETURN(ShapeSource source, YadeSuperellipsoidSource());
  return BuildLevelSetShape(source, YadeSuperellipsoidOptions());
}

}  // namespace granular
