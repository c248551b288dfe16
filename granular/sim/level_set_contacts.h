// level_set_contacts.h -- contact kernels of the DEM stepping loop for pairs and wall contacts
// that involve a level-set (LS-DEM) body (thesis §2.2, eq. 2.2-2.6, Appendix A eq. A.2).
//
// Geometry comes from granular/contact/level_set_contact.h (LS-LS: DetectLevelSetContact) or from
// the LS body's level set evaluated at a sphere's centre (LS-sphere) or at the LS body's surface
// nodes (LS-wall); the force at every contact point is the DEM engine's own law,
// HookeContactForce (hooke_contact.h), so LS-DEM and DEM share one force model. Rules:
//   kMaxPenetration  one contact point (the deepest node, eq. A.2) with one tangential history
//                    per pair; when another node becomes the deepest the stored spring is
//                    projected onto the new tangent plane (HookeContactForce does this).
//   kSumOverNodes    every penetrating node is a contact point with its own tangential history,
//                    matched from step to step by LevelSetContactPoint::key (eq. 2.5-2.6).
//   kAreaWeighted    as kSumOverNodes, but node z's springs and dashpots are scaled by
//                    w_z = A_z / A_ref (A_z its area share, A_ref = `reference_area`), i.e. the
//                    pair's k_n [N/m] is read as a pressure stiffness k_p = k_n / A_ref [Pa/m].
// An LS-sphere pair always has a single point: the sphere's centre c, at φ(c) from the LS
// surface along ∇φ, overlaps by δ = r − φ(c) (exact while φ is a true distance). Rolling
// resistance is not applied to LS contacts: the shape itself resists rolling.
//
// Conventions as in hooke_contact.h and io/snapshot.h: normals point from the second body
// (wall) towards the first body; forces are those on the first body. SI units.
#ifndef GRANULAR_SIM_LEVEL_SET_CONTACTS_H_
#define GRANULAR_SIM_LEVEL_SET_CONTACTS_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "granular/boundary/wall.h"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/level_set_contact.h"
#include "granular/contact/pair_parameters.h"
#include "granular/geometry/level_set_shape.h"

namespace granular {

// One contact point of a contact involving an LS body, kept between steps (history) and for
// snapshots (geometry and force as last evaluated). Trivially copyable (checkpoints copy bytes).
struct LevelSetContactRecord {
  uint64_t key = 0;  // LevelSetContactPoint::key (wall contacts: node index); see the rules
  ContactHistory history;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // world [m]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, second (wall) -> first
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // on the first body [N]
  double overlap = 0.0;                              // [m]
  double elastic_energy = 0.0;  // ½ k_n δ² + ½ k_t |Δs|² of this point's springs [J]
};

struct LevelSetContactSettings {
  LevelSetContactOptions options;  // rule and whether both surfaces are sampled
  double reference_area = 0.0;     // A_ref of kAreaWeighted [m²] (2D: [m]); > 0 for that rule
};

// A body as the contact kernels see it. `shape` == nullptr: a sphere (disk) of `radius`.
struct ContactBody {
  const LevelSetShape* shape = nullptr;
  double radius = 0.0;  // sphere radius (LS bodies: unused)
  Pose pose;            // world pose; periodic images already shifted
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
};

struct LevelSetContactResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();          // on the first body [N]
  Eigen::Vector3d torque_first = Eigen::Vector3d::Zero();   // about its centre [N m]
  Eigen::Vector3d torque_second = Eigen::Vector3d::Zero();  // about its centre (pairs only)
  double max_overlap = 0.0;                                 // [m]
  bool touching = false;
};

// A pair in which at least one body is an LS body. `records` holds the previous step's points
// (sorted by key) on entry and this step's on return; empty when not touching. `scratch` is a
// caller-owned buffer (one per thread). `effective_mass` m* [kg] for the restitution damping.
// `node_cache` (optional, per pair, LS-LS only) lets detection reuse its node lists; it changes
// the cost, never the result.
LevelSetContactResult LevelSetPairContact(const ContactBody& first, const ContactBody& second,
                                          const PairParameters& params, double effective_mass,
                                          double dt, const LevelSetContactSettings& settings,
                                          std::vector<LevelSetContactRecord>* records,
                                          std::vector<LevelSetContactPoint>* scratch,
                                          LevelSetNodeCache* node_cache = nullptr);

// An LS body against a wall: its surface nodes in the wall's proximity (the deepest with
// kMaxPenetration, all penetrating nodes otherwise). No contact while the body's centre is behind
// the wall (as for spheres; the domain guard reports such particles). `mass` [kg] of the body.
// `node_cache` (optional, per body and wall) keeps a static plane's near nodes between steps
// (LevelSetNodeCache, only `pose_first` and `nodes[0]` used); cost only, never the result.
LevelSetContactResult LevelSetWallContact(const ContactBody& body, const Wall& wall, double time,
                                          const PairParameters& params, double mass, double dt,
                                          const LevelSetContactSettings& settings,
                                          std::vector<LevelSetContactRecord>* records,
                                          LevelSetNodeCache* node_cache = nullptr);

// Re-expresses a pair's records for the opposite (first, second) order: normals, forces and
// springs change sign; keys swap their direction bit and are re-sorted.
void SwapLevelSetRecords(std::vector<LevelSetContactRecord>* records);

}  // namespace granular

#endif  // GRANULAR_SIM_LEVEL_SET_CONTACTS_H_
