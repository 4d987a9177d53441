// frame_time_bench: where the decoder's time goes, for production-size meshes (issue 33). A
// measurement tool, not part of the default build (apps/CMakeLists.txt).
//
// usage: frame_time_bench timeline FILE.ltmc [--runs N]
//   Decodes FILE N times (default 3), each from open, as a player would, and prints one line of
//   medians over the runs: open to the first frame (the key frame), open to the GOP's first
//   intermediate frame (the wait for the factorisation), and the median of the frames after it.
//   tests/bench/scale.sh reads that line.
//
// usage: frame_time_bench breakdown INPUT [REST_OBJ] [--repeats N] [--clusters K] [--modes M]
//   INPUT is an OBJ/PLY folder or a .pc2/.mdd with REST_OBJ; its first frame is the key frame.
//   Builds the decoder's system on it (ReconstructionSystem::build, the encoder's anchors, 16
//   extra), then times, each as the median of N repeats (default 7): one frame's solve (the
//   right-hand side from K cluster matrices, default 32, and labels of spatial clusters, then the
//   two triangular solves), LdltFactor::solve3 alone, the sum of M residual modes (default 40, the
//   encoder's; int16 coefficients) and the copy out to float; and beside them a read of the
//   factor's arrays once (a STREAM-like sum), the least a solve that reads L twice can cost.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "codec/common/local_frame.h"
#include "codec/common/reconstruction.h"
#include "codec/common/residual_modes.h"
#include "codec/common/sparse_cholesky.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/anchors.h"
#include "frame_list.h"
#include "mesh_file.h"
#include "point_cache.h"
#include "recording_cholesky.h"
#include "run_timer.h"

namespace ltmc {
namespace {
using bench::median;
using bench::Stopwatch;

int timeline(const std::string& path, int runs) {
  std::vector<double> to_key, to_first, per_frame;
  uint32_t frames = 0, vertices = 0;
  for (int run = 0; run < runs; ++run) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) throw std::runtime_error(path + ": cannot open");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(file, std::fclose);
    Stopwatch open_clock;
    StdioSource source(file);
    SequenceDecoder decoder(source);
    if (!decoder.open()) throw std::runtime_error(path + ": " + decoder.error());
    vertices = decoder.header().vertex_count;
    std::vector<float> xyz;
    std::vector<double> frame_seconds;
    uint32_t t = 0;
    for (;; ++t) {
      Stopwatch frame_clock;
      const SequenceDecoder::Status status = decoder.next_frame(xyz);
      if (status == SequenceDecoder::Status::kEnd) break;
      if (status != SequenceDecoder::Status::kFrame) throw std::runtime_error(path + ": " + decoder.error());
      if (t == 0) to_key.push_back(open_clock.seconds());
      if (t == 1) to_first.push_back(open_clock.seconds());
      if (t >= 2) frame_seconds.push_back(frame_clock.seconds());
    }
    if (t < 3) throw std::runtime_error(path + ": fewer than 3 frames");
    frames = t;
    per_frame.push_back(median(frame_seconds));
  }
  std::printf("timeline %s: %u vertices, %u frames, %d runs: open to frame 0 %.1f ms, open to frame 1 %.1f ms, "
              "frames 2.. %.2f ms each (medians)\n",
              path.c_str(), vertices, frames, runs, 1e3 * median(to_key), 1e3 * median(to_first), 1e3 * median(per_frame));
  return 0;
}

struct KeyFrame {
  std::vector<double> positions;
  std::vector<uint32_t> faces;
};

KeyFrame read_key_frame(const std::string& input, const std::string& rest) {
  KeyFrame key;
  if (meshio::is_point_cache_path(input)) {
    if (rest.empty()) throw std::runtime_error(input + ": a point cache needs a rest OBJ for its faces");
    meshio::MeshData mesh = meshio::read_mesh(rest);
    meshio::PointCacheReader cache(input);
    if (cache.info().vertex_count != mesh.vertex_count())
      throw std::runtime_error(input + ": its vertex count differs from " + rest + "'s");
    key.positions = cache.read_frame(0);
    key.faces = std::move(mesh.faces);
  } else {
    meshio::MeshData mesh = meshio::read_mesh(meshio::list_frames(input).front());
    key.positions = std::move(mesh.positions);
    key.faces = std::move(mesh.faces);
  }
  return key;
}

template <typename Work>
double median_seconds(int repeats, Work&& work) {
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch clock;
    work();
    times.push_back(clock.seconds());
  }
  return median(times);
}

// Keeps a result alive, so that the compiler cannot drop the loop that made it.
volatile double sink = 0;

void print_part(const char* what, double seconds, double bytes) {
  if (bytes > 0)
    std::printf("| %-58s | %9.2f | %9.1f | %6.2f |\n", what, 1e3 * seconds, bytes / 1e6, bytes / seconds / 1e9);
  else
    std::printf("| %-58s | %9.2f | %9s | %6s |\n", what, 1e3 * seconds, "", "");
}

int breakdown(const std::string& input, const std::string& rest, int repeats, uint32_t clusters, uint32_t modes) {
  const KeyFrame key = read_key_frame(input, rest);
  const size_t vertex_count = key.positions.size() / 3, face_count = key.faces.size() / 3;
  std::vector<uint8_t> face_used(face_count, 0);
  for (size_t j = 0; j < face_count; ++j) {
    const uint32_t* f = &key.faces[3 * j];
    const double* p = key.positions.data();
    face_used[j] = frame_is_usable(p + 3 * f[0], p + 3 * f[1], p + 3 * f[2]);
  }
  const std::vector<uint32_t> anchors = choose_anchors(key.positions, key.faces, face_used, 16);

  // Labels of spatial clusters, as k-means on the transforms gives on a moving body: each face
  // takes the nearest of `clusters` well-spread seed vertices (farthest-point sampling) to its centroid.
  const std::vector<uint32_t> seeds = choose_anchors(key.positions, key.faces, face_used, clusters - 1);
  std::vector<uint32_t> labels(face_count, 0);
  for (size_t j = 0; j < face_count; ++j) {
    double c[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c[k] += key.positions[3 * size_t(key.faces[3 * j + r]) + k] / 3;
    double best = std::numeric_limits<double>::max();
    for (size_t s = 0; s < seeds.size() && s < clusters; ++s) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += std::pow(c[k] - key.positions[3 * size_t(seeds[s]) + k], 2);
      if (d < best) best = d, labels[j] = uint32_t(s);
    }
  }
  std::mt19937 random(33);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Matrix3d> matrices(clusters);
  for (Eigen::Matrix3d& m : matrices) {
    m.setIdentity();
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) += noise(random);
  }
  std::vector<double> anchor_positions;
  for (uint32_t a : anchors)
    for (int k = 0; k < 3; ++k) anchor_positions.push_back(key.positions[3 * size_t(a) + k]);

  ReconstructionSystem system(SolverBackend::kCholmod);
  if (!system.build(key.positions, key.faces, face_used, anchors)) throw std::runtime_error(system.error());
  bench::FactorRecording recording;
  bench::factor_recording = &recording;
  Stopwatch factor_clock;
  const bool factored = system.factor();
  const double factor_seconds = factor_clock.seconds();
  bench::factor_recording = nullptr;
  if (!factored) throw std::runtime_error(system.error());
  const LdltFactor& f = *recording.factor;
  std::vector<double> positions;
  if (!system.solve(labels, matrices, anchor_positions, positions)) throw std::runtime_error(system.error());

  const double nnz = double(f.panel_value_start.back());
  const double panel_rows = double(f.panel_row_start.back()), panels = double(f.panel_first_column.size());
  const double factor_bytes = nnz * 8 + panel_rows * 4 + 12.0 * panels + 8.0 * f.n + 4.0 * f.n;  // L, panels, D, P
  std::printf("key frame: %s: %zu vertices, %zu faces, %zu anchors; factor: n %u, nnz(L) %.0f in %.0f panels "
              "(%.1f columns each) with %.0f rows below them (%.1f MB), factored in %.2f s; %u clusters, %u modes, "
              "%d repeats\n",
              input.c_str(), vertex_count, face_count, anchors.size(), f.n, nnz, panels - 1, f.n / (panels - 1),
              panel_rows, factor_bytes / 1e6, factor_seconds, clusters, modes, repeats);

  const double frame = median_seconds(repeats, [&] {
    if (!system.solve(labels, matrices, anchor_positions, positions)) throw std::runtime_error(system.error());
  });
  std::vector<double> b = positions, solve_scratch;
  const double solve3 = median_seconds(repeats, [&] {
    b = positions;
    f.solve3(b.data(), solve_scratch);
  });
  const double copy_b = median_seconds(repeats, [&] { b = positions; });

  // Residual modes: int16 coefficients (the narrowest the decoder keeps) and values of the size
  // the encoder's give, added to the frame in the solve's scratch memory, as the decoder does.
  std::uniform_int_distribution<int> coefficient(-2000, 2000);
  std::vector<int64_t> vertex_major(vertex_count * modes);
  for (int64_t& c : vertex_major) c = coefficient(random);
  ModeCoefficients coefficients;
  coefficients.assign(vertex_major, modes);
  std::vector<int64_t>().swap(vertex_major);
  std::vector<double> scaled_values(3 * size_t(modes));
  for (double& v : scaled_values) v = 1e-7 * noise(random);
  const double mode_sum = median_seconds(repeats, [&] { coefficients.add_to(scaled_values.data(), positions, system.scratch()); });

  // The copy out, as SequenceDecoder's to_float.
  std::vector<float> xyz;
  const double copy_out = median_seconds(repeats, [&] {
    xyz.resize(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
      if (!(std::fabs(positions[i]) <= double(std::numeric_limits<float>::max()))) throw std::runtime_error("range");
      xyz[i] = float(positions[i]);
    }
  });

  // The physical limit: the factor's arrays read once, with four sums so that the adds do not bound it.
  const uint32_t* rows = f.rows();
  const double* values = f.values();
  const size_t count = f.panel_value_start.back(), row_count = f.panel_row_start.back();
  const double read_factor = median_seconds(repeats, [&] {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    uint64_t r0 = 0, r1 = 0;
    size_t p = 0;
    for (; p + 4 <= count; p += 4) s0 += values[p], s1 += values[p + 1], s2 += values[p + 2], s3 += values[p + 3];
    for (; p < count; ++p) s0 += values[p];
    for (p = 0; p + 2 <= row_count; p += 2) r0 += rows[p], r1 += rows[p + 1];
    for (; p < row_count; ++p) r0 += rows[p];
    for (size_t q = 0; q < f.panel_first_column.size(); ++q)
      r1 += f.panel_first_column[q] + f.panel_value_start[q] + f.panel_row_start[q];
    for (uint32_t j = 0; j < f.n; ++j) s1 += f.diagonal[j] + f.permutation[j];
    sink = s0 + s1 + s2 + s3 + double(r0 + r1);
  });
  // And a plain read of a large array of its own, the machine's read bandwidth without the factor's layout.
  std::vector<double> plain(size_t(factor_bytes / 8), 1.0);
  const double read_plain = median_seconds(repeats, [&] {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (size_t p = 0; p + 4 <= plain.size(); p += 4) s0 += plain[p], s1 += plain[p + 1], s2 += plain[p + 2], s3 += plain[p + 3];
    sink = s0 + s1 + s2 + s3;
  });

  const double work_vector_bytes = 32.0 * f.n;  // solve3's rows of 4 doubles
  const double mode_bytes = 2.0 * modes * vertex_count + 2 * 8.0 * 3 * vertex_count;
  std::printf("| %-58s | %9s | %9s | %6s |\n", "part of one frame", "ms", "MB read", "GB/s");
  std::printf("|%s|%s|%s|%s|\n", std::string(60, '-').c_str(), std::string(11, '-').c_str(), std::string(11, '-').c_str(),
              std::string(8, '-').c_str());
  print_part("solve(): right-hand side + anchors + solve3 + finite check", frame, 0);
  print_part("  of which solve3 (both triangular solves; L read twice)", solve3 - copy_b, 2 * factor_bytes);
  print_part("  the rest: right-hand side, anchors, finite check", frame - (solve3 - copy_b), 0);
  print_part("residual modes' sum (int16 coefficients)", mode_sum, mode_bytes);
  print_part("copy out to float", copy_out, 8.0 * 3 * vertex_count);
  print_part("total of the above", frame + mode_sum + copy_out, 0);
  print_part("reading the factor's arrays once (L, D, P, panel offsets)", read_factor, factor_bytes);
  print_part("reading a plain array of the same bytes once", read_plain, factor_bytes);
  std::printf("solve3's work vector: %.1f MB (rows of 4 doubles, scattered into and gathered from)\n", work_vector_bytes / 1e6);
  return 0;
}

int run(int argc, char** argv) {
  const std::string usage =
      "usage: frame_time_bench timeline FILE.ltmc [--runs N] | breakdown INPUT [REST_OBJ] [--repeats N] [--clusters K] "
      "[--modes M]";
  if (argc < 3) throw std::runtime_error(usage);
  const std::string mode = argv[1];
  std::string input, rest;
  int repeats = mode == "timeline" ? 3 : 7;
  uint32_t clusters = 32, modes = 40;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--runs" || arg == "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--clusters" && i + 1 < argc)
      clusters = uint32_t(std::max(1, std::atoi(argv[++i])));
    else if (arg == "--modes" && i + 1 < argc)
      modes = uint32_t(std::max(0, std::atoi(argv[++i])));
    else if (input.empty())
      input = arg;
    else if (rest.empty() && mode == "breakdown")
      rest = arg;
    else
      throw std::runtime_error(usage);
  }
  if (mode == "timeline") return timeline(input, repeats);
  if (mode == "breakdown") return breakdown(input, rest, repeats, clusters, modes);
  throw std::runtime_error(usage);
}

}  // namespace
}  // namespace ltmc

int main(int argc, char** argv) {
  try {
    return ltmc::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "frame_time_bench: %s\n", e.what());
    return 1;
  }
}
