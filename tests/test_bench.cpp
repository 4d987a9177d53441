// ltmc-bench's measuring parts: the paper's rate formula, the baselines, Draco's vertex order, and
// the decoder memory probe.
#include <sys/mman.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "app_common.h"
#include "bench/baseline_global.h"
#include "bench/baseline_spectral.h"
#include "bench/decoder_memory.h"
#include "bench/draco_method.h"
#include "bench/paper_rate.h"

using namespace ltmc;

namespace {

// A wavy sheet of side × side vertices, two triangles per square.
bench::BenchSequence wavy_sheet(uint32_t side) {
  bench::BenchSequence s;
  s.input = "wavy sheet";
  s.vertex_count = side * side;
  std::vector<double> p;
  for (uint32_t y = 0; y < side; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      double u = double(x) / (side - 1), v = double(y) / (side - 1);
      p.insert(p.end(), {u, v, 0.1 * std::sin(6 * u) * std::cos(5 * v)});
    }
  for (uint32_t y = 0; y + 1 < side; ++y)
    for (uint32_t x = 0; x + 1 < side; ++x) {
      uint32_t a = y * side + x, b = a + 1, c = a + side, d = c + 1;
      s.faces.insert(s.faces.end(), {a, b, d, a, d, c});
    }
  s.frames.push_back(p);
  return s;
}

bench::BenchSequence sample_frames(uint32_t count) {
  app::MeshSequence files = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  bench::BenchSequence s;
  s.input = LTMC_SAMPLE_DIR;
  s.faces = files.faces;
  s.vertex_count = files.vertex_count;
  FrameSource source = app::mesh_frame_source(files);
  s.frames.resize(count);
  std::string error;
  for (uint32_t t = 0; t < count; ++t) REQUIRE(source(t, s.frames[t], error));
  return s;
}

bool touch_64_mib(const std::vector<uint8_t>&) {
  const size_t size = size_t(64) << 20;
  // mmap, not new: the sanitizers' allocators may keep large blocks away from the count.
  void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return false;
  std::memset(p, 1, size);
  munmap(p, size);
  return true;
}

bool refuse(const std::vector<uint8_t>&) { return false; }

}  // namespace

TEST_CASE("Eq. 11 gives the paper's 30.74 bpvf for crane at 256 clusters", "[bench]") {
  bench::PaperRate rate = bench::paper_eq11_rate(256, 20000, 10002);
  CHECK(rate.total() == Approx(30.74).margin(0.005));
  CHECK(rate.labels_bpvf == Approx(8.0 * 20000 / 10002));
  CHECK(bench::fixed_label_bits(1) == 0);
  CHECK(bench::fixed_label_bits(200) == 8);
}

TEST_CASE("global baseline is exact when the whole mesh moves by one affine map per frame", "[bench]") {
  bench::BenchSequence s = wavy_sheet(12);
  for (int t = 1; t < 4; ++t) {
    std::vector<double> moved = s.frames[0];
    for (size_t i = 0; i < moved.size(); i += 3) {
      double x = moved[i], y = moved[i + 1], z = moved[i + 2];
      moved[i] = 1.1 * x + 0.2 * t * y + 0.3;
      moved[i + 1] = -0.1 * t * x + 0.9 * y + 0.05 * z;
      moved[i + 2] = z + 0.4 * t;
    }
    s.frames.push_back(moved);
  }
  bench::MethodResult r = bench::run_global_baseline(s, 4, 10);
  CHECK(r.key == "global-4");
  CHECK(r.errors.kg_percent < 1e-8);
  CHECK(r.bpvf == Approx(12.0 * 64 * 4 / 144 + 2.0 / 4));
}

TEST_CASE("spectral baseline error falls as coefficients are added", "[bench]") {
  bench::BenchSequence s = wavy_sheet(16);
  bench::MethodResult few = bench::run_spectral_baseline(s, 8);
  bench::MethodResult many = bench::run_spectral_baseline(s, 100);
  CHECK(few.key == "spectral-8");
  CHECK(many.errors.kg_percent < 0.5 * few.errors.kg_percent);
  CHECK(many.errors.normal_error_deg < few.errors.normal_error_deg);
  CHECK(many.bpvf == Approx(3.0 * 100 * 64 / 256));
  // The cap for small meshes: at most half the vertex count.
  CHECK(bench::run_spectral_baseline(s, 1000).key == "spectral-128");
}

TEST_CASE("Draco's vertex order is undone before the error is measured", "[bench]") {
  bench::BenchSequence s = sample_frames(2);
  bench::MethodResult fine = bench::run_draco(s, 20, 1, 1, nullptr, 0);
  // Without the matching, Draco's reordering alone would make the error of the order of the mesh.
  CHECK(fine.errors.kg_percent < 1e-3);
  CHECK(fine.errors.max_vertex_error < 1e-3);
  bench::MethodResult coarse = bench::run_draco(s, 8, 1, 1, nullptr, 0);
  CHECK(coarse.errors.kg_percent > fine.errors.kg_percent);
  CHECK(coarse.bytes < fine.bytes);
}

TEST_CASE("decoder memory probe reports the peak of a child that only decodes", "[bench]") {
  bench::DecoderMemoryProbe probe({touch_64_mib, refuse});
  const long floor_before = probe.peak_kib(-1, {});
  // The parent grows by 96 MiB after the probe started: that must not show in the children's figures.
  std::vector<uint8_t> ballast(size_t(96) << 20, 7);
  // Keeps the ballast's allocation and its writes from being optimised away, as a check on its
  // bytes did (which asserted nothing about the probe).
  asm volatile("" : : "r"(ballast.data()) : "memory");
  const long floor = probe.peak_kib(-1, {});
  const long peak = probe.peak_kib(0, std::vector<uint8_t>(1000, 1));
  CHECK(floor < floor_before + 8 * 1024);
  CHECK(peak >= 64 * 1024);
  CHECK(peak - floor >= 60 * 1024);
  CHECK_THROWS(probe.peak_kib(1, {}));
  CHECK(probe.peak_kib(-1, {}) > 0);  // still serving after a failed decode
}
