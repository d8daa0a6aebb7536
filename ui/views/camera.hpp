// Orbit camera of the viewport: a point it looks at, a distance and two angles. Pure math over
// Eigen (no Qt, no GL), so framing, orbit, pan and zoom are unit-tested on their own.
#pragma once

#include <Eigen/Core>

namespace fg::ui {

struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // the orbit centre
  double distance = 3.0;                             // eye to target, > 0
  double yaw = 0.0;    // radians about +Y; 0 looks down −Z (the eye on +Z)
  double pitch = 0.0;  // radians, clamped to (−π/2, π/2)
  double fov_y = 0.6;  // vertical field of view, radians

  Eigen::Vector3d eye() const;
  // Unit vectors of the camera frame in world space.
  Eigen::Vector3d forward() const;
  Eigen::Vector3d right() const;
  Eigen::Vector3d up() const;

  // Looks at the centre of the box [lo, hi] (3-vectors) from far enough that its bounding
  // sphere fits the view at `aspect` (width / height), keeping the current angles.
  void frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double aspect);
  // Turns about the target by (d_yaw, d_pitch) radians.
  void orbit(double d_yaw, double d_pitch);
  // Moves the target in the view plane by a fraction of the view's height (dx right, dy up).
  void pan(double dx, double dy);
  // Scales the distance by `factor` (< 1 comes closer), never to 0.
  void zoom(double factor);

  // 4×4 column-vector matrices (OpenGL conventions, clip z in [−1, 1]).
  Eigen::Matrix4f view_matrix() const;
  Eigen::Matrix4f projection_matrix(double aspect) const;
  // Pixel position (x right, y down; 0…width, 0…height) of world point p, and its depth in front
  // of the eye (≤ 0 behind it).
  Eigen::Vector3d project(const Eigen::Vector3d& p, int width, int height) const;

  // Near and far planes around the framed content.
  double near_plane() const { return distance * 0.01; }
  double far_plane() const { return distance * 100.0; }
};

}  // namespace fg::ui
