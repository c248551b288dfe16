#include "granular/geometry/shape_sources.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include "Eigen/Dense"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "granular/common/check.h"
#include "granular/common/constants.h"

namespace granular {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Range of superellipsoid exponents: below 0.1 the gauge powers (|x|^20) lose precision; above 1
// the gauge is no longer C² on the coordinate planes and the Newton solve below is ill posed.
constexpr double kMinSuperExponent = 0.1;
constexpr double kMaxSuperExponent = 1.0;
// Surface samples that seed the closest-point solve: dense enough (about 0.08 R apart in 3D)
// that the nearest sample lies in the basin of the global closest point.
constexpr int kSuperSamples3d = 2048;
constexpr int kSuperSamples2d = 1024;
constexpr int kNewtonMaxIterations = 30;
// Relative step of the central-difference Hessian of the gauge function (sqrt of machine epsilon
// times the shape size balances truncation and rounding errors).
constexpr double kHessianRelativeStep = 1e-6;
// Newton stops when the KKT residual is below this fraction of the shape size.
constexpr double kNewtonRelativeTolerance = 1e-13;

absl::Status CheckPositive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    return absl::InvalidArgumentError(absl::StrCat(what, " must be > 0 m, got ", value));
  }
  return absl::OkStatus();
}

// A degree-1 homogeneous "gauge" g (g(λx) = λ g(x)): the solid is g <= 1 and x / g(x) is the
// radial projection of x onto the surface.
class Gauge {
 public:
  virtual ~Gauge() = default;
  virtual double Value(const Eigen::Vector3d& x) const = 0;
  virtual Eigen::Vector3d Gradient(const Eigen::Vector3d& x) const = 0;
};

class SuperellipseGauge : public Gauge {
 public:
  SuperellipseGauge(const Eigen::Vector2d& half_extents, double exponent)
      : a_(half_extents), n_(exponent) {}
  double Value(const Eigen::Vector3d& x) const override {
    return std::pow(std::pow(std::abs(x.x() / a_.x()), n_) + std::pow(std::abs(x.y() / a_.y()), n_),
                    1.0 / n_);
  }
  Eigen::Vector3d Gradient(const Eigen::Vector3d& x) const override {
    const double g = Value(x);
    if (g == 0.0) return Eigen::Vector3d::Zero();
    // ∂g/∂x = g^(1−n) |x/a|^(n−1) sgn(x) / a.
    const double scale = std::pow(g, 1.0 - n_);
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    for (int axis = 0; axis < 2; ++axis) {
      const double u = x[axis] / a_[axis];
      gradient[axis] = scale * std::pow(std::abs(u), n_ - 1.0) * (u < 0 ? -1.0 : 1.0) / a_[axis];
    }
    return gradient;
  }

 private:
  Eigen::Vector2d a_;
  double n_;
};

class SuperellipsoidGauge : public Gauge {
 public:
  SuperellipsoidGauge(const Eigen::Vector3d& half_extents, double epsilon_e, double epsilon_n)
      : r_(half_extents), ee_(epsilon_e), en_(epsilon_n) {}
  // g = F^(εn/2), F = (|x/rx|^(2/εe) + |y/ry|^(2/εe))^(εe/εn) + |z/rz|^(2/εn).
  double Value(const Eigen::Vector3d& x) const override { return std::pow(F(x), en_ / 2.0); }
  Eigen::Vector3d Gradient(const Eigen::Vector3d& x) const override {
    const double f = F(x);
    if (f == 0.0) return Eigen::Vector3d::Zero();
    const double ux = x.x() / r_.x(), uy = x.y() / r_.y(), uz = x.z() / r_.z();
    const double pe = 2.0 / ee_, pn = 2.0 / en_;
    const double a = std::pow(std::abs(ux), pe) + std::pow(std::abs(uy), pe);
    Eigen::Vector3d dF = Eigen::Vector3d::Zero();
    if (a > 0.0) {
      // d/dx A^(εe/εn) = (εe/εn) A^(εe/εn − 1) pe |u|^(pe−1) sgn(u) / rx, and (εe/εn) pe = pn.
      const double outer = pn * std::pow(a, ee_ / en_ - 1.0);
      dF.x() = outer * std::pow(std::abs(ux), pe - 1.0) * (ux < 0 ? -1.0 : 1.0) / r_.x();
      dF.y() = outer * std::pow(std::abs(uy), pe - 1.0) * (uy < 0 ? -1.0 : 1.0) / r_.y();
    }
    dF.z() = pn * std::pow(std::abs(uz), pn - 1.0) * (uz < 0 ? -1.0 : 1.0) / r_.z();
    return (en_ / 2.0) * std::pow(f, en_ / 2.0 - 1.0) * dF;
  }

 private:
  double F(const Eigen::Vector3d& x) const {
    const double pe = 2.0 / ee_, pn = 2.0 / en_;
    const double a =
        std::pow(std::abs(x.x() / r_.x()), pe) + std::pow(std::abs(x.y() / r_.y()), pe);
    return std::pow(a, ee_ / en_) + std::pow(std::abs(x.z() / r_.z()), pn);
  }
  Eigen::Vector3d r_;
  double ee_, en_;
};

// Signed distance to the surface g = 1 of a convex gauge body: the nearest of a set of surface
// samples seeds a Newton solve of the closest-point (KKT) conditions
//   x − p + λ ∇g(x) = 0,   g(x) = 1,
// with a central-difference Hessian of g; the result is radially projected onto g = 1 so it is a
// surface point, and the smaller of it and the seed distance is returned.
class GaugeDistance {
 public:
  GaugeDistance(std::unique_ptr<Gauge> gauge, int dimension, double size)
      : gauge_(std::move(gauge)), dimension_(dimension), size_(size) {
    const int count = dimension == 2 ? kSuperSamples2d : kSuperSamples3d;
    samples_.reserve(count);
    for (int i = 0; i < count; ++i) {
      Eigen::Vector3d u;
      if (dimension == 2) {
        const double angle = 2.0 * kPi * i / count;
        u = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      } else {
        // Fibonacci sphere: z uniform in (−1, 1), golden-angle azimuth.
        const double z = 1.0 - (2.0 * i + 1.0) / count;
        const double rho = std::sqrt(1.0 - z * z);
        const double azimuth = i * kPi * (3.0 - std::sqrt(5.0));
        u = Eigen::Vector3d(rho * std::cos(azimuth), rho * std::sin(azimuth), z);
      }
      samples_.push_back(u / gauge_->Value(u));
    }
  }

  double operator()(const Eigen::Vector3d& query) const {
    Eigen::Vector3d p = query;
    if (dimension_ == 2) p.z() = 0.0;
    double best_sq = kInf;
    Eigen::Vector3d x = samples_.front();
    for (const Eigen::Vector3d& s : samples_) {
      const double d_sq = (s - p).squaredNorm();
      if (d_sq < best_sq) {
        best_sq = d_sq;
        x = s;
      }
    }
    const double seed_distance = std::sqrt(best_sq);
    const double sign = gauge_->Value(p) < 1.0 ? -1.0 : 1.0;
    const double refined = Refine(p, x);
    return sign * std::min(seed_distance, refined);
  }

 private:
  Eigen::Vector4d Residual(const Eigen::Vector3d& p, const Eigen::Vector3d& x,
                           double lambda) const {
    Eigen::Vector4d r;
    r.head<3>() = x - p + lambda * gauge_->Gradient(x);
    r[3] = (gauge_->Value(x) - 1.0) * size_;  // scaled to a length like the first three rows
    return r;
  }

  double Refine(const Eigen::Vector3d& p, Eigen::Vector3d x) const {
    Eigen::Vector3d gradient = gauge_->Gradient(x);
    double lambda = (p - x).dot(gradient) / gradient.squaredNorm();
    const double step = kHessianRelativeStep * size_;
    const double tolerance = kNewtonRelativeTolerance * size_;
    Eigen::Vector4d residual = Residual(p, x, lambda);
    for (int iteration = 0; iteration < kNewtonMaxIterations; ++iteration) {
      if (residual.norm() < tolerance) break;
      gradient = gauge_->Gradient(x);
      Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
      for (int axis = 0; axis < dimension_; ++axis) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[axis] = step;
        hessian.col(axis) = (gauge_->Gradient(x + e) - gauge_->Gradient(x - e)) / (2.0 * step);
      }
      hessian = 0.5 * (hessian + hessian.transpose()).eval();
      Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();
      jacobian.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() + lambda * hessian;
      jacobian.block<3, 1>(0, 3) = gradient;
      jacobian.block<1, 3>(3, 0) = size_ * gradient.transpose();
      const Eigen::Vector4d delta = jacobian.fullPivLu().solve(-residual);
      if (!delta.allFinite()) break;
      // Backtracking on the residual norm keeps the iteration from leaving the seed's basin.
      double alpha = 1.0;
      bool improved = false;
      for (int halving = 0; halving < 20; ++halving, alpha *= 0.5) {
        const Eigen::Vector3d x_try = x + alpha * delta.head<3>();
        const double lambda_try = lambda + alpha * delta[3];
        const Eigen::Vector4d r_try = Residual(p, x_try, lambda_try);
        if (r_try.norm() < residual.norm()) {
          x = x_try;
          lambda = lambda_try;
          residual = r_try;
          improved = true;
          break;
        }
      }
      if (!improved) break;
    }
    const double g = gauge_->Value(x);
    if (!(g > 0.0)) return kInf;
    return (x / g - p).norm();
  }

  std::unique_ptr<Gauge> gauge_;
  int dimension_;
  double size_;
  std::vector<Eigen::Vector3d> samples_;
};

double SegmentDistance2d(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double Cross2d(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

// Proper or touching intersection of closed segments ab and cd.
bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double d1 = Cross2d(b - a, c - a), d2 = Cross2d(b - a, d - a);
  const double d3 = Cross2d(d - c, a - c), d4 = Cross2d(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  auto on_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                       const Eigen::Vector2d& r) {  // r on pq, given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return (d1 == 0 && on_segment(a, b, c)) || (d2 == 0 && on_segment(a, b, d)) ||
         (d3 == 0 && on_segment(c, d, a)) || (d4 == 0 && on_segment(c, d, b));
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, §5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

// Solid angle of triangle abc seen from the origin (Van Oosterom & Strackee 1983).
double SolidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

double SquareBarSignedDistance(const Eigen::Vector3d& p, const Bar& bar) {
  const Eigen::Vector3d axis = bar.end - bar.start;
  const double length = axis.norm();
  const Eigen::Vector3d u = axis / length;
  Eigen::Vector3d v = bar.up - bar.up.dot(u) * u;
  v.normalize();
  const Eigen::Vector3d w = u.cross(v);
  const Eigen::Vector3d d = p - 0.5 * (bar.start + bar.end);
  return BoxSignedDistance(Eigen::Vector3d(d.dot(u), d.dot(v), d.dot(w)),
                           Eigen::Vector3d(0.5 * length, bar.half_thickness, bar.half_thickness));
}

}  // namespace

double BoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& half_extents) {
  const Eigen::Vector3d q = p.cwiseAbs() - half_extents;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double CapsuleSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, double radius) {
  const Eigen::Vector3d ab = b - a;
  const double length_sq = ab.squaredNorm();
  const double t = length_sq > 0.0 ? std::clamp((p - a).dot(ab) / length_sq, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm() - radius;
}

absl::StatusOr<ShapeSource> Disk(double radius) {
  if (auto status = CheckPositive("disk radius", radius); !status.ok()) return status;
  ShapeSource source;
  source.name = "disk";
  source.dimension = 2;
  source.signed_distance = [radius](const Eigen::Vector3d& p) { return p.head<2>().norm() - radius; };
  source.bounds_min = Eigen::Vector3d(-radius, -radius, 0.0);
  source.bounds_max = Eigen::Vector3d(radius, radius, 0.0);
  return source;
}

absl::StatusOr<ShapeSource> Rectangle(const Eigen::Vector2d& half_extents) {
  for (int axis = 0; axis < 2; ++axis) {
    if (auto status = CheckPositive("rectangle half extent", half_extents[axis]); !status.ok()) {
      return status;
    }
  }
  ShapeSource source;
  source.name = "rectangle";
  source.dimension = 2;
  const Eigen::Vector3d h(half_extents.x(), half_extents.y(), 1.0);
  source.signed_distance = [h](const Eigen::Vector3d& p) {
    return BoxSignedDistance(Eigen::Vector3d(p.x(), p.y(), 0.0), h);
  };
  source.bounds_min = Eigen::Vector3d(-h.x(), -h.y(), 0.0);
  source.bounds_max = Eigen::Vector3d(h.x(), h.y(), 0.0);
  return source;
}

absl::StatusOr<ShapeSource> Superellipse(const Eigen::Vector2d& half_extents, double exponent) {
  for (int axis = 0; axis < 2; ++axis) {
    if (auto status = CheckPositive("superellipse half extent", half_extents[axis]);
        !status.ok()) {
      return status;
    }
  }
  // n >= 2 keeps the gauge convex and C²-smooth enough for the Newton solve; n <= 20 keeps
  // |x/a|^n representable.
  if (!(exponent >= 2.0 && exponent <= 2.0 / kMinSuperExponent)) {
    return absl::InvalidArgumentError(
        absl::StrCat("superellipse exponent must be in [2, 20], got ", exponent));
  }
  auto distance = std::make_shared<GaugeDistance>(
      std::make_unique<SuperellipseGauge>(half_extents, exponent), 2, half_extents.maxCoeff());
  ShapeSource source;
  source.name = "superellipse";
  source.dimension = 2;
  source.signed_distance = [distance](const Eigen::Vector3d& p) { return (*distance)(p); };
  source.bounds_min = Eigen::Vector3d(-half_extents.x(), -half_extents.y(), 0.0);
  source.bounds_max = Eigen::Vector3d(half_extents.x(), half_extents.y(), 0.0);
  return source;
}

absl::StatusOr<ShapeSource> Polygon(const std::vector<Eigen::Vector2d>& outline) {
  const int n = static_cast<int>(outline.size());
  if (n < 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("polygon needs >= 3 vertices, got ", n));
  }
  for (int i = 0; i < n; ++i) {
    if (!outline[i].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("polygon vertex ", i, " is not finite"));
    }
    if (outline[i] == outline[(i + 1) % n]) {
      return absl::InvalidArgumentError(
          absl::StrCat("polygon vertices ", i, " and ", (i + 1) % n, " coincide"));
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (SegmentsIntersect(outline[i], outline[(i + 1) % n], outline[j], outline[(j + 1) % n])) {
        return absl::InvalidArgumentError(
            absl::StrCat("polygon edges ", i, " and ", j, " intersect: outline is not simple"));
      }
    }
  }
  double area2 = 0.0;
  Eigen::Vector2d lo = outline[0], hi = outline[0];
  for (int i = 0; i < n; ++i) {
    area2 += Cross2d(outline[i], outline[(i + 1) % n]);
    lo = lo.cwiseMin(outline[i]);
    hi = hi.cwiseMax(outline[i]);
  }
  if (area2 == 0.0) return absl::InvalidArgumentError("polygon has zero area");
  auto vertices = std::make_shared<std::vector<Eigen::Vector2d>>(outline);
  ShapeSource source;
  source.name = "polygon";
  source.dimension = 2;
  source.signed_distance = [vertices](const Eigen::Vector3d& query) {
    const Eigen::Vector2d p = query.head<2>();
    const std::vector<Eigen::Vector2d>& v = *vertices;
    const int count = static_cast<int>(v.size());
    double distance = kInf;
    bool inside = false;
    for (int i = 0, j = count - 1; i < count; j = i++) {
      distance = std::min(distance, SegmentDistance2d(p, v[j], v[i]));
      // Crossing parity of the ray towards +x (half-open rule on y avoids double counting).
      if ((v[i].y() > p.y()) != (v[j].y() > p.y())) {
        const double x_cross =
            v[j].x() + (p.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
        if (p.x() < x_cross) inside = !inside;
      }
    }
    return inside ? -distance : distance;
  };
  source.bounds_min = Eigen::Vector3d(lo.x(), lo.y(), 0.0);
  source.bounds_max = Eigen::Vector3d(hi.x(), hi.y(), 0.0);
  return source;
}

absl::StatusOr<ShapeSource> Sphere(double radius) {
  if (auto status = CheckPositive("sphere radius", radius); !status.ok()) return status;
  ShapeSource source;
  source.name = "sphere";
  source.dimension = 3;
  source.signed_distance = [radius](const Eigen::Vector3d& p) { return p.norm() - radius; };
  source.bounds_min = Eigen::Vector3d::Constant(-radius);
  source.bounds_max = Eigen::Vector3d::Constant(radius);
  return source;
}

absl::StatusOr<ShapeSource> Box(const Eigen::Vector3d& half_extents) {
  for (int axis = 0; axis < 3; ++axis) {
    if (auto status = CheckPositive("box half extent", half_extents[axis]); !status.ok()) {
      return status;
    }
  }
  ShapeSource source;
  source.name = "box";
  source.dimension = 3;
  source.signed_distance = [half_extents](const Eigen::Vector3d& p) {
    return BoxSignedDistance(p, half_extents);
  };
  source.bounds_min = -half_extents;
  source.bounds_max = half_extents;
  return source;
}

absl::StatusOr<ShapeSource> Superellipsoid(const Eigen::Vector3d& half_extents, double epsilon_e,
                                           double epsilon_n) {
  for (int axis = 0; axis < 3; ++axis) {
    if (auto status = CheckPositive("superellipsoid half extent", half_extents[axis]);
        !status.ok()) {
      return status;
    }
  }
  for (double epsilon : {epsilon_e, epsilon_n}) {
    if (!(epsilon >= kMinSuperExponent && epsilon <= kMaxSuperExponent)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "superellipsoid exponents must be in [0.1, 1], got epsilon_e = ", epsilon_e,
          ", epsilon_n = ", epsilon_n));
    }
  }
  auto distance = std::make_shared<GaugeDistance>(
      std::make_unique<SuperellipsoidGauge>(half_extents, epsilon_e, epsilon_n), 3,
      half_extents.maxCoeff());
  ShapeSource source;
  source.name = "superellipsoid";
  source.dimension = 3;
  source.signed_distance = [distance](const Eigen::Vector3d& p) { return (*distance)(p); };
  source.bounds_min = -half_extents;
  source.bounds_max = half_extents;
  return source;
}

double SuperellipsoidVolume(const Eigen::Vector3d& half_extents, double epsilon_e,
                            double epsilon_n) {
  auto beta = [](double a, double b) {
    return std::exp(std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b));
  };
  return 2.0 * half_extents.prod() * epsilon_e * epsilon_n *
         beta(epsilon_e / 2.0, epsilon_e / 2.0) * beta(epsilon_n / 2.0 + 1.0, epsilon_n);
}

absl::StatusOr<ShapeSource> TriangleMesh(const std::vector<Eigen::Vector3d>& vertices,
                                         const std::vector<std::array<int, 3>>& triangles) {
  if (vertices.size() < 4 || triangles.size() < 4) {
    return absl::InvalidArgumentError(absl::StrCat(
        "a closed triangle mesh needs >= 4 vertices and >= 4 triangles, got ", vertices.size(),
        " and ", triangles.size()));
  }
  const int num_vertices = static_cast<int>(vertices.size());
  for (size_t v = 0; v < vertices.size(); ++v) {
    if (!vertices[v].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("mesh vertex ", v, " is not finite"));
    }
  }
  std::map<std::pair<int, int>, int> directed_edges;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const std::array<int, 3>& tri = triangles[t];
    for (int corner = 0; corner < 3; ++corner) {
      if (tri[corner] < 0 || tri[corner] >= num_vertices) {
        return absl::InvalidArgumentError(absl::StrCat("triangles[", t, "] has vertex index ",
                                                       tri[corner], " outside [0, ",
                                                       num_vertices, ")"));
      }
    }
    const Eigen::Vector3d& a = vertices[tri[0]];
    if ((vertices[tri[1]] - a).cross(vertices[tri[2]] - a).norm() == 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("triangles[", t, "] is degenerate"));
    }
    for (int corner = 0; corner < 3; ++corner) {
      if (++directed_edges[{tri[corner], tri[(corner + 1) % 3]}] > 1) {
        return absl::InvalidArgumentError(
            absl::StrCat("mesh edge (", tri[corner], ", ", tri[(corner + 1) % 3],
                         ") is used twice in one direction: the mesh is not consistently "
                         "oriented or not manifold"));
      }
    }
  }
  for (const auto& [edge, count] : directed_edges) {
    if (directed_edges.find({edge.second, edge.first}) == directed_edges.end()) {
      return absl::InvalidArgumentError(absl::StrCat("mesh edge (", edge.first, ", ", edge.second,
                                                     ") has no opposite: the mesh is not closed"));
    }
  }
  double volume6 = 0.0;
  Eigen::Vector3d lo = vertices[0], hi = vertices[0];
  for (const Eigen::Vector3d& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  for (const std::array<int, 3>& tri : triangles) {
    volume6 += vertices[tri[0]].dot(vertices[tri[1]].cross(vertices[tri[2]]));
  }
  if (volume6 == 0.0) return absl::InvalidArgumentError("mesh encloses zero volume");
  // Outward winding makes the winding number +1 inside; an inward mesh gives −1.
  const double orientation = volume6 > 0.0 ? 1.0 : -1.0;
  auto mesh = std::make_shared<std::pair<std::vector<Eigen::Vector3d>,
                                         std::vector<std::array<int, 3>>>>(vertices, triangles);
  ShapeSource source;
  source.name = "triangle_mesh";
  source.dimension = 3;
  source.signed_distance = [mesh, orientation](const Eigen::Vector3d& p) {
    const auto& [verts, tris] = *mesh;
    double distance_sq = kInf;
    double solid_angle = 0.0;
    for (const std::array<int, 3>& tri : tris) {
      const Eigen::Vector3d& a = verts[tri[0]];
      const Eigen::Vector3d& b = verts[tri[1]];
      const Eigen::Vector3d& c = verts[tri[2]];
      distance_sq = std::min(distance_sq, (ClosestPointOnTriangle(p, a, b, c) - p).squaredNorm());
      solid_angle += SolidAngle(a - p, b - p, c - p);
    }
    const double winding = orientation * solid_angle / (4.0 * kPi);
    const double distance = std::sqrt(distance_sq);
    return winding > 0.5 ? -distance : distance;
  };
  source.bounds_min = lo;
  source.bounds_max = hi;
  return source;
}

absl::StatusOr<ShapeSource> BarUnion(const std::string& name, const std::vector<Bar>& bars) {
  if (bars.empty()) return absl::InvalidArgumentError("bar union needs at least one bar");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
  for (size_t i = 0; i < bars.size(); ++i) {
    const Bar& bar = bars[i];
    if (!(bar.half_thickness > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat("bars[", i, "].half_thickness must be > 0 m, got ",
                                                     bar.half_thickness));
    }
    if (!((bar.end - bar.start).norm() > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat("bars[", i, "] has zero length"));
    }
    if (bar.section == BarSection::kSquare &&
        !((bar.up - bar.up.dot((bar.end - bar.start).normalized()) *
                        (bar.end - bar.start).normalized())
              .norm() > 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("bars[", i, "].up must not be parallel to the bar"));
    }
    // A square section's corners reach √2 half-thicknesses from the axis.
    const double reach =
        bar.section == BarSection::kRound ? bar.half_thickness : std::sqrt(2.0) * bar.half_thickness;
    lo = lo.cwiseMin(bar.start.cwiseMin(bar.end) - Eigen::Vector3d::Constant(reach));
    hi = hi.cwiseMax(bar.start.cwiseMax(bar.end) + Eigen::Vector3d::Constant(reach));
  }
  auto shared_bars = std::make_shared<std::vector<Bar>>(bars);
  ShapeSource source;
  source.name = name;
  source.dimension = 3;
  source.distance_is_exact = false;
  source.signed_distance = [shared_bars](const Eigen::Vector3d& p) {
    double distance = kInf;
    for (const Bar& bar : *shared_bars) {
      distance = std::min(distance, bar.section == BarSection::kRound
                                        ? CapsuleSignedDistance(p, bar.start, bar.end,
                                                                bar.half_thickness)
                                        : SquareBarSignedDistance(p, bar));
    }
    return distance;
  };
  source.bounds_min = lo;
  source.bounds_max = hi;
  return source;
}

}  // namespace granular
