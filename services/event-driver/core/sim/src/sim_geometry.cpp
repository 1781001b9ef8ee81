#include "mmeloc/event_driver/sim_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

namespace mmeloc::event_driver::sim {

ImageEllipse project_disc(const Eigen::Matrix3d& K, const Eigen::Vector3d& center_E,
                          const Eigen::Vector3d& normal_E, double radius_m) {
  ImageEllipse e;
  const Eigen::Vector3d n = normal_E.normalized();
  const Eigen::Vector3d& c = center_E;
  const double d = n.dot(c);
  const Eigen::Matrix3d Q = d * d * Eigen::Matrix3d::Identity() -
                            d * (c * n.transpose() + n * c.transpose()) +
                            (c.squaredNorm() - radius_m * radius_m) * n * n.transpose();
  const Eigen::Matrix3d Kinv = K.inverse();
  Eigen::Matrix3d C = Kinv.transpose() * Q * Kinv;
  // Conic a x^2 + 2 b x y + c y^2 + 2 d x + 2 e y + f = 0, with the quadratic part made
  // positive definite (the disc's inside is where the form is negative).
  if (C(0, 0) + C(1, 1) < 0.0) C = -C;
  const Eigen::Matrix2d A = C.topLeftCorner<2, 2>();
  const Eigen::Vector2d b = C.topRightCorner<2, 1>();
  if (A.determinant() <= 0.0) return e;  // hyperbola or parabola: the disc reaches the camera plane
  const Eigen::Vector2d x0 = -A.ldlt().solve(b);
  // At the centre the form is k = f + b . x0; the ellipse is (x - x0)^T A (x - x0) = -k.
  const double k = C(2, 2) + b.dot(x0);
  if (k >= 0.0) return e;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(A);
  const Eigen::Vector2d ev = es.eigenvalues();  // ascending: the smaller gives the major axis
  e.center = x0;
  e.semi_major_px = std::sqrt(-k / ev(0));
  e.semi_minor_px = std::sqrt(-k / ev(1));
  const Eigen::Vector2d major = es.eigenvectors().col(0);
  double angle = std::atan2(major.y(), major.x());
  if (angle <= -std::numbers::pi / 2) angle += std::numbers::pi;
  if (angle > std::numbers::pi / 2) angle -= std::numbers::pi;
  e.angle_rad = angle;
  e.valid = true;
  return e;
}

float fast_atan2(float y, float x) {
  // atan(z) on [0, 1] by a degree-11 odd minimax polynomial (max error ~1e-6 rad), folded to
  // the other octants with atan(z) = pi/2 - atan(1/z) and the quadrant signs.
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay;
  const float mn = ax > ay ? ay : ax;
  if (mx == 0.0f) return 0.0f;
  const float z = mn / mx;
  const float z2 = z * z;
  float r =
      z *
      (0.99997726f +
       z2 * (-0.33262347f +
             z2 * (0.19354346f + z2 * (-0.11643287f + z2 * (0.05265332f + z2 * -0.01172120f)))));
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0.0f) r = 3.14159274f - r;
  return y < 0.0f ? -r : r;
}

}  // namespace mmeloc::event_driver::sim
