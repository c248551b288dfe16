#ifndef GRANULAR_SIM_PROTO_VECTOR_H_
#define GRANULAR_SIM_PROTO_VECTOR_H_

// The one conversion from the config's proto::Vector3 to Eigen, shared by config validation,
// system building, the runner and the studies' observables.

#include "Eigen/Core"
#include "proto/study.pb.h"

namespace granular {

inline Eigen::Vector3d ToEigen(const proto::Vector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

inline double Norm(const proto::Vector3& v) { return ToEigen(v).norm(); }

}  // namespace granular

#endif  // GRANULAR_SIM_PROTO_VECTOR_H_
