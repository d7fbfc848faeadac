// Basic numeric types for granpack. All quantities are SI, double precision.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace granpack {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Index = std::int64_t;

inline constexpr double kPi = 3.14159265358979323846;

// Symmetric part of the outer product a b^T.
inline Mat3 symmetric_outer(const Vec3& a, const Vec3& b) {
  const Mat3 o = a * b.transpose();
  return 0.5 * (o + o.transpose());
}

}  // namespace granpack
