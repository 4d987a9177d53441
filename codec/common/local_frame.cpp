#include "codec/common/local_frame.h"

#include <cmath>

namespace ltmc {

Eigen::Matrix3d local_frame(const double* p1, const double* p2, const double* p3) {
  Eigen::Vector3d a(p1[0], p1[1], p1[2]);
  Eigen::Vector3d e1 = Eigen::Vector3d(p2[0], p2[1], p2[2]) - a;
  Eigen::Vector3d e2 = Eigen::Vector3d(p3[0], p3[1], p3[2]) - a;
  Eigen::Vector3d n = e1.cross(e2);
  double length = n.norm();
  Eigen::Matrix3d v;
  v.col(0) = e1;
  v.col(1) = e2;
  v.col(2) = length > 0 ? Eigen::Vector3d(n / std::sqrt(length)) : Eigen::Vector3d::Zero();
  return v;
}

bool frame_is_usable(const double* p1, const double* p2, const double* p3) {
  Eigen::Vector3d a(p1[0], p1[1], p1[2]), b(p2[0], p2[1], p2[2]), c(p3[0], p3[1], p3[2]);
  if (!a.allFinite() || !b.allFinite() || !c.allFinite()) return false;
  double longest = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  double twice_area = (b - a).cross(c - a).norm();
  // twice_area / longest^2 bounds the sine of the smallest angle from below (up to a factor of 2).
  if (!(longest > 0) || !(twice_area > 1e-6 * longest)) return false;
  Eigen::Matrix3d inverse = local_frame(p1, p2, p3).inverse();
  return inverse.allFinite();
}

}  // namespace ltmc
