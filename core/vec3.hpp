// Small vector types used across core/: Eigen fixed-size vectors, nothing more.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace propice {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec3f = Eigen::Vector3f;
}  // namespace propice
