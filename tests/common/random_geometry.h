// Seeded random rotations and vectors for the estimation tests.
#pragma once

#include <random>

#include <Eigen/Geometry>

namespace dexmpc::testing {

// A rotation drawn uniformly (a normalized Gaussian quaternion).
inline Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// Each coordinate uniform in [-half_width, half_width].
inline Eigen::Vector3d UniformVector(std::mt19937& rng, double half_width) {
  std::uniform_real_distribution<double> uniform(-half_width, half_width);
  return Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
}

}  // namespace dexmpc::testing
