#include "codec/encoder/gop_frames.h"

#include <cfloat>
#include <cmath>

namespace ltmc {

HeldFrame::HeldFrame(std::vector<double> positions) {
  bool exact = true;
  for (double x : positions)
    if (!(std::fabs(x) <= FLT_MAX) || double(float(x)) != x) {
      exact = false;
      break;
    }
  if (exact)
    narrow_ = std::make_shared<const std::vector<float>>(positions.begin(), positions.end());
  else
    wide_ = std::make_shared<const std::vector<double>>(std::move(positions));
}

const std::vector<double>& HeldFrame::positions(std::vector<double>& scratch) const {
  if (wide_) return *wide_;
  scratch.clear();
  if (narrow_) scratch.assign(narrow_->begin(), narrow_->end());
  return scratch;
}

}  // namespace ltmc
