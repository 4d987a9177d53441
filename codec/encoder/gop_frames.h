#pragma once
// A GOP's frames as the encoder holds them while it codes the GOP, 3 coordinates per vertex each:
// in float32 where every coordinate of the frame is a float32 value exactly (a point cache's, a
// live encoder's frames), half the memory of double, else in double (an OBJ's 17 digits). Either
// way a frame gives back exactly the doubles it was made from, so the bytes do not depend on how
// it is held.
#include <cstdint>
#include <memory>
#include <vector>

namespace ltmc {

class HeldFrame {
 public:
  HeldFrame() = default;
  explicit HeldFrame(std::vector<double> positions);

  size_t size() const { return narrow_ ? narrow_->size() : wide_ ? wide_->size() : 0; }
  bool narrow() const { return narrow_ != nullptr; }
  // The frame in double: the held vector itself, or `scratch` filled from the float one.
  const std::vector<double>& positions(std::vector<double>& scratch) const;
  // Vertex v's 3 coordinates, into out[0..2].
  void vertex(uint32_t v, double* out) const {
    if (narrow_) {
      const float* p = narrow_->data() + 3 * size_t(v);
      out[0] = p[0], out[1] = p[1], out[2] = p[2];
    } else {
      const double* p = wide_->data() + 3 * size_t(v);
      out[0] = p[0], out[1] = p[1], out[2] = p[2];
    }
  }

 private:
  // Shared, so that the halves of a GOP split in two hold its frames once.
  std::shared_ptr<const std::vector<float>> narrow_;
  std::shared_ptr<const std::vector<double>> wide_;
};

// frames[m] is the GOP's frame m (its key frame first).
using GopFrames = std::vector<HeldFrame>;

}  // namespace ltmc
