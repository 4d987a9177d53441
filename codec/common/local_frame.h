#pragma once
// The paper's local frame of a triangle (Eq. 1–3): its two edges from the first corner and a
// fourth vertex off the face, v4 = v1 + (e1 × e2) / sqrt(|e1 × e2|), so that the frame scales like
// the edges. A face's motion from key frame to target is Q = Ṽ V⁻¹ (Eq. 4).
#include <Eigen/Dense>

namespace ltmc {

// V = [e1 e2 v4-v1] of the triangle (p1, p2, p3), each a pointer to x y z.
Eigen::Matrix3d local_frame(const double* p1, const double* p2, const double* p3);

// Whether a key-frame triangle is safe to build the solver from: not a sliver whose frame inverse
// would blow up (sine of its sharpest angle above 1e-6) and with a finite inverse.
bool frame_is_usable(const double* p1, const double* p2, const double* p3);

}  // namespace ltmc
