#pragma once
// Cuts: frames that jump to another pose (two sequences joined, a capture restarted), where a new
// GOP must start, since no transform from the key frame follows the jump.
#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

namespace ltmc {

// Mean length of the faces' edges (each face's three, shared edges counted once per face).
double mean_edge_length(const std::vector<double>& positions, const std::vector<uint32_t>& faces);

// Mean distance that the vertices move from `previous` to `current`.
double mean_displacement(const std::vector<double>& previous, const std::vector<double>& current);

// A cut: a frame whose mean displacement from the frame before is above kCutFactor times the
// median displacement of the sequence's frames, and above the first frame's mean edge length.
// Natural motion stays under 3.2 times the median on the shared sequences; joining two poses
// makes a jump of 8 (crane) to 12 (the sample) times it.
constexpr double kCutFactor = 5;
inline bool is_cut(double displacement, double median_displacement, double mean_edge) {
  return displacement > kCutFactor * median_displacement && displacement > mean_edge;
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
