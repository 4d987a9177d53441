#include "codec/encoder/error_measures.h"

#include <algorithm>
#include <cmath>

namespace ltmc {

ErrorAccumulator::ErrorAccumulator(const std::vector<uint32_t>& faces, bool with_normals)
    : faces_(faces), with_normals_(with_normals) {
  for (size_t j = 0; j + 2 < faces.size(); j += 3)
    for (int r = 0; r < 3; ++r) {
      uint32_t a = faces[j + r], b = faces[j + (r + 1) % 3];
      if (a != b) edges_.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
}

static void face_normal(const std::vector<double>& p, const uint32_t* f, double n[3]) {
  double u[3], v[3];
  for (int k = 0; k < 3; ++k) u[k] = p[3 * f[1] + k] - p[3 * f[0] + k], v[k] = p[3 * f[2] + k] - p[3 * f[0] + k];
  n[0] = u[1] * v[2] - u[2] * v[1];
  n[1] = u[2] * v[0] - u[0] * v[2];
  n[2] = u[0] * v[1] - u[1] * v[0];
}

void ErrorAccumulator::add_frame(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = a.size() / 3;
  vertex_count_ = n;
  double centroid[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) centroid[k] += a[3 * i + k] / double(n);
  double error2 = 0, frame_max = 0;
  for (size_t i = 0; i < n; ++i) {
    double e = 0;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(b[3 * i + k])) finite_ = false;
      double d = a[3 * i + k] - b[3 * i + k];
      e += d * d;
      spread2_ += (a[3 * i + k] - centroid[k]) * (a[3 * i + k] - centroid[k]);
    }
    error2 += e;
    frame_max = std::max(frame_max, std::sqrt(e));
  }
  error2_ += error2;
  frame_error2_.push_back(error2);
  frame_max_error_.push_back(frame_max);
  max_error_ = std::max(max_error_, frame_max);
  double frame_angle_area = 0, frame_area = 0;
  for (const auto& [u, v] : edges_) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (a[3 * u + k] - a[3 * v + k]) * (a[3 * u + k] - a[3 * v + k]);
    edge_sum_ += std::sqrt(d);
  }
  edge_count_ += edges_.size();
  for (size_t j = 0; with_normals_ && j + 2 < faces_.size(); j += 3) {
    double na[3], nb[3];
    face_normal(a, &faces_[j], na);
    face_normal(b, &faces_[j], nb);
    double la = std::sqrt(na[0] * na[0] + na[1] * na[1] + na[2] * na[2]);
    double lb = std::sqrt(nb[0] * nb[0] + nb[1] * nb[1] + nb[2] * nb[2]);
    if (!(la > 0)) continue;  // zero original area carries no weight
    double angle = 90.0;      // a decoded face that collapsed counts as 90°
    if (lb > 0 && std::isfinite(lb)) {
      double c = (na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2]) / (la * lb);
      angle = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
    }
    frame_angle_area += angle * la;
    frame_area += la;
  }
  normal_angle_area_ += frame_angle_area;
  normal_area_ += frame_area;
  frame_normal_error_.push_back(frame_area > 0 ? frame_angle_area / frame_area : 0.0);
}

void ErrorAccumulator::append(const ErrorAccumulator& later) {
  error2_ += later.error2_;
  spread2_ += later.spread2_;
  edge_sum_ += later.edge_sum_;
  edge_count_ += later.edge_count_;
  max_error_ = std::max(max_error_, later.max_error_);
  normal_angle_area_ += later.normal_angle_area_;
  normal_area_ += later.normal_area_;
  if (later.vertex_count_) vertex_count_ = later.vertex_count_;
  finite_ = finite_ && later.finite_;
  frame_error2_.insert(frame_error2_.end(), later.frame_error2_.begin(), later.frame_error2_.end());
  frame_max_error_.insert(frame_max_error_.end(), later.frame_max_error_.begin(), later.frame_max_error_.end());
  frame_normal_error_.insert(frame_normal_error_.end(), later.frame_normal_error_.begin(),
                             later.frame_normal_error_.end());
}

ErrorSummary ErrorAccumulator::summary() const {
  ErrorSummary s;
  s.frames = uint32_t(frame_error2_.size());
  s.finite = finite_;
  if (s.frames == 0) return s;
  s.kg_percent = spread2_ > 0 ? 100.0 * std::sqrt(error2_ / spread2_) : 0.0;
  double mean_edge = edge_count_ ? edge_sum_ / double(edge_count_) : 1.0;
  if (!(mean_edge > 0)) mean_edge = 1.0;
  s.mean_edge = mean_edge;
  double sum = 0;
  for (double e2 : frame_error2_) {
    double e = std::sqrt(e2 / double(vertex_count_)) / mean_edge;
    s.eq12_per_frame.push_back(e);
    sum += e;
    s.eq12_max = std::max(s.eq12_max, e);
  }
  s.eq12_mean = sum / s.frames;
  s.max_vertex_error = max_error_ / mean_edge;
  for (double m : frame_max_error_) s.max_vertex_error_per_frame.push_back(m / mean_edge);
  s.normal_error_per_frame = frame_normal_error_;
  s.normal_error_deg = normal_area_ > 0 ? normal_angle_area_ / normal_area_ : 0.0;
  return s;
}

}  // namespace ltmc
