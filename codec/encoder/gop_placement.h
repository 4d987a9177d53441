#pragma once
// Where GOPs start: at frame 0, at cuts (frames that jump to another pose: two sequences joined, a
// capture restarted, which no transform from the key frame follows), and every gop_length frames
// after either.
#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

namespace ltmc {

// The first frame of each GOP of frames 0..frame_count-1, and frame_count last: GOPs every
// gop_length frames from 0 and from each cut, except that a last GOP before a cut or the end that
// is shorter than half of gop_length joins the one before (a key frame and a set of residual modes
// for a handful of frames cost more than the longer GOP's extra error).
std::vector<uint32_t> gop_boundaries(uint32_t frame_count, uint32_t gop_length, const std::vector<uint32_t>& cuts);

// Mean length of the faces' edges (each face's three, shared edges counted once per face).
double mean_edge_length(const std::vector<double>& positions, const std::vector<uint32_t>& faces);

// Mean distance that the vertices move from `previous` to `current`.
double mean_displacement(const std::vector<double>& previous, const std::vector<double>& current);

// A jump: a frame whose mean displacement from the frame before is above kCutFactor times the
// median displacement of the sequence's frames, above the first frame's mean edge length, and
// above kCutJump times the displacement of the frame before. Natural motion stays under 3.2 times
// the median on the shared sequences; joining two poses makes a jump of 8 (crane) to 12 (the
// sample) times it. The last test tells a jump from motion that speeds up, which a live encoder
// needs: there the median is of the frames so far, and crane, which starts from rest, reaches 12
// times the median of its first 17 frames while it speeds up by at most 1.5 times per frame (a
// jump is 11 to 12 times the frame before).
constexpr double kCutFactor = 5;
constexpr double kCutJump = 3;
inline bool is_jump(double displacement, double previous_displacement, double median_displacement, double mean_edge) {
  return displacement > kCutFactor * median_displacement && displacement > mean_edge &&
         displacement > kCutJump * previous_displacement;
}

// A cut: a jump after which the motion is back down, the frame after moving less than 1 / kCutJump
// as far. A jump to another pose is one frame's; on either side of it the motion is each pose's
// own. A burst of fast motion goes on after its first frame: chickenCrossing's frame 260 moves 8
// times the median, then 18, 22 and 12 times it; frame 284 8 times, then 8 to 12 for ten frames.
// Key frames there were the wrong trade: 2.096 bpvf at KG 0.260 % with them, 1.946 at 0.269
// without (the defaults). A last frame, with none after it, is no cut (its key frame would serve
// one frame).
inline bool is_cut(double displacement, double previous_displacement, double next_displacement,
                   double median_displacement, double mean_edge) {
  return is_jump(displacement, previous_displacement, median_displacement, mean_edge) &&
         displacement > kCutJump * next_displacement;
}

// The median of the values added so far, for a live input, whose displacements arrive one by one:
// the element at index n / 2 of the n values sorted, as std::nth_element picks it for a whole file.
class RunningMedian {
 public:
  void add(double value);
  double median() const { return upper_.empty() ? 0 : upper_.top(); }

 private:
  std::priority_queue<double> lower_;                                        // the smaller floor(n / 2)
  std::priority_queue<double, std::vector<double>, std::greater<double>> upper_;  // the larger ceil(n / 2)
};

}  // namespace ltmc
