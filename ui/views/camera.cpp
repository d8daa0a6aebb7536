#include "ui/views/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace fg::ui {

namespace {
// Short of the pole so that `up` stays defined.
constexpr double max_pitch = std::numbers::pi / 2 - 1e-3;
}  // namespace

Eigen::Vector3d OrbitCamera::forward() const {
  return Eigen::Vector3d(-std::sin(yaw) * std::cos(pitch), -std::sin(pitch),
                         -std::cos(yaw) * std::cos(pitch));
}

Eigen::Vector3d OrbitCamera::right() const {
  return forward().cross(Eigen::Vector3d::UnitY()).normalized();
}

Eigen::Vector3d OrbitCamera::up() const {
  return right().cross(forward());
}

Eigen::Vector3d OrbitCamera::eye() const {
  return target - distance * forward();
}

void OrbitCamera::frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double aspect) {
  target = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-9);
  // The sphere fits the narrower of the two fields of view, with a small margin.
  const double half_fov = 0.5 * fov_y * std::min(1.0, aspect);
  distance = 1.1 * radius / std::sin(half_fov);
}

void OrbitCamera::orbit(double d_yaw, double d_pitch) {
  yaw = std::remainder(yaw + d_yaw, 2 * std::numbers::pi);
  pitch = std::clamp(pitch + d_pitch, -max_pitch, max_pitch);
}

void OrbitCamera::pan(double dx, double dy) {
  // The view's height at the target's depth, so the content follows the cursor.
  const double height = 2 * distance * std::tan(0.5 * fov_y);
  target += height * (dx * right() + dy * up());
}

void OrbitCamera::zoom(double factor) {
  distance = std::max(distance * factor, 1e-9);
}

Eigen::Matrix4f OrbitCamera::view_matrix() const {
  const Eigen::Vector3d f = forward(), r = right(), u = up(), e = eye();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = r.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -r.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m.cast<float>();
}

Eigen::Matrix4f OrbitCamera::projection_matrix(double aspect) const {
  const double n = near_plane(), f = far_plane();
  const double t = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m.cast<float>();
}

Eigen::Vector3d OrbitCamera::project(const Eigen::Vector3d& p, int width, int height) const {
  const Eigen::Vector4d clip = projection_matrix(double(width) / height).cast<double>() *
                               view_matrix().cast<double>() * p.homogeneous();
  const double depth = clip.w();
  const double x = clip.x() / depth, y = clip.y() / depth;
  return {0.5 * (x + 1) * width, 0.5 * (1 - y) * height, depth};
}

}  // namespace fg::ui
