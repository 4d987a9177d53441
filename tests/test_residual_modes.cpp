// Residual modes (codec/common/residual_modes.h, codec/encoder/residual_mode_fit.h): the integer
// predictions both sides share, the fit, and what they do to a real file's error.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "chunk_edit.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/residual_mode_fit.h"
#include "codec/encoder/sequence_encoder.h"
#include "codec/encoder/splitmix64.h"
#include "decoded_error.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "mesh_file.h"
#include "test_files.h"

using namespace ltmc;

namespace {

// A 3 × 3 grid of vertices, two triangles per cell.
std::vector<uint32_t> grid_faces() {
  std::vector<uint32_t> faces;
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 2; ++x) {
      uint32_t v = 3 * y + x;
      faces.insert(faces.end(), {v, v + 1, v + 4, v, v + 4, v + 3});
    }
  return faces;
}


}  // namespace

TEST_CASE("lower neighbours are the vertices sharing a face, of lower index, once each", "[modes]") {
  LowerNeighbours n = LowerNeighbours::of(grid_faces(), 9);
  REQUIRE(n.start.size() == 10);
  REQUIRE(n.start[1] == 0);  // vertex 0 has none below it
  std::vector<uint32_t> of4(n.index.begin() + n.start[4], n.index.begin() + n.start[5]);
  REQUIRE(of4 == std::vector<uint32_t>{0, 1, 3});  // 5, 7 and 8 are above it
}

TEST_CASE("the depth-first order walks the mesh from vertex 0, always to the lowest unvisited neighbour", "[modes]") {
  // The grid's walk by hand (spec §3.3): 0 1 2, then 5 (2's only unvisited neighbour), 4 (5's
  // lowest), 3, 6, 7, 8; each vertex after the first has a neighbour before it.
  const CoefficientOrder order = CoefficientOrder::depth_first(grid_faces(), 9);
  REQUIRE(order.vertex_at == std::vector<uint32_t>{0, 1, 2, 5, 4, 3, 6, 7, 8});
  REQUIRE(order.vertex_count() == 9);
  // Vertex 4, at position 4, comes after 0, 1 and 5 (positions 0, 1, 3) of its neighbours.
  std::vector<uint32_t> at4(order.earlier.index.begin() + order.earlier.start[4],
                            order.earlier.index.begin() + order.earlier.start[5]);
  REQUIRE(at4 == std::vector<uint32_t>{0, 1, 3});
  for (uint32_t k = 1; k < 9; ++k) REQUIRE(order.earlier.start[k + 1] > order.earlier.start[k]);
  // A second part starts at its lowest vertex; a vertex on no face is a part of its own.
  std::vector<uint32_t> two_parts = grid_faces();
  for (uint32_t& v : two_parts) v = v + 10;
  two_parts.insert(two_parts.end(), {9, 11, 10});
  const CoefficientOrder parts = CoefficientOrder::depth_first(two_parts, 20);
  REQUIRE(parts.vertex_at == std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 15, 14, 13, 16, 17, 18,
                                                    19});
  // The input's order is the identity, with the lower neighbours.
  const CoefficientOrder input = CoefficientOrder::input(grid_faces(), 9);
  REQUIRE(input.vertex_at.empty());
  REQUIRE(input.vertex(5) == 5);
  REQUIRE(input.earlier.index == LowerNeighbours::of(grid_faces(), 9).index);
}

TEST_CASE("the decoder's compact reconstruction of coefficients equals reconstruct_coefficients then assign", "[modes]") {
  // In each of the three widths ModeCoefficients keeps (int16, int32, double).
  const uint32_t vertices = 9, modes = 3;
  for (const CoefficientOrder& n : {CoefficientOrder::input(grid_faces(), vertices),
                                    CoefficientOrder::depth_first(grid_faces(), vertices)}) {
  // Residuals of 1, 2^20 and 2^30 at every vertex: the coefficients add up along the lower
  // neighbours to past 2^15, then past 2^31.
  for (int32_t step : {1, 1 << 10, 1 << 20, 1 << 30}) {
    std::vector<int32_t> residuals(vertices * modes);
    for (size_t k = 0; k < residuals.size(); ++k) residuals[k] = step - int32_t(k % 5);
    ModeCoefficients assigned, reconstructed;
    std::vector<int64_t> back;
    REQUIRE(reconstruct_coefficients(residuals, modes, n, back));
    assigned.assign(back, modes);
    REQUIRE(reconstructed.reconstruct(residuals, modes, n));
    const double values[9] = {0.5, -1.25, 2, 3, 0.125, -4, 1, 1, -1};
    std::vector<double> a(3 * vertices, 1.0), b(3 * vertices, 1.0), scratch;
    assigned.add_to(values, a, scratch);
    reconstructed.add_to(values, b, scratch);
    REQUIRE(a == b);
  }
  }
}

TEST_CASE("coefficients and mode values come back exactly from their residuals", "[modes]") {
  const uint32_t vertices = 9, modes = 3;
  for (const CoefficientOrder& n : {CoefficientOrder::input(grid_faces(), vertices),
                                    CoefficientOrder::depth_first(grid_faces(), vertices)}) {
  uint64_t random = 7;
  std::vector<int64_t> coefficients(vertices * modes);
  for (uint32_t v = 0; v < vertices; ++v)
    for (uint32_t i = 0; i < modes; ++i)
      coefficients[v * modes + i] = int64_t(100 * (v % 3) + 10 * i) - int64_t(splitmix64_next(random) % 5);  // smooth + noise
  std::vector<int32_t> residuals;
  REQUIRE(coefficient_residuals(coefficients, modes, n, residuals));
  std::vector<int64_t> back;
  REQUIRE(reconstruct_coefficients(residuals, modes, n, back));
  REQUIRE(back == coefficients);
  // A smooth field costs less than its values: the neighbours' mean predicts it.
  double raw = 0, predicted = 0;
  for (size_t i = 0; i < residuals.size(); ++i) raw += std::fabs(double(coefficients[i])), predicted += std::abs(residuals[i]);
  REQUIRE(predicted < raw / 2);
  }

  std::vector<int64_t> values;
  for (int frame = 0; frame < 6; ++frame)
    for (uint32_t i = 0; i < modes * 3; ++i) values.push_back(int64_t(frame * frame) - int64_t(i));
  for (bool by_mode : {false, true}) {
    std::vector<int32_t> value_residuals;
    REQUIRE(mode_value_residuals(values, modes, by_mode, value_residuals));
    std::vector<int64_t> values_back;
    REQUIRE(reconstruct_mode_values(value_residuals, modes, by_mode, values_back));
    REQUIRE(values_back == values);
    if (by_mode) {  // mode 0's x through the frames, each against the frame before: 0, 1, 3, 5, 7, 9
      REQUIRE(value_residuals[0] == 0);
      REQUIRE(std::vector<int32_t>(value_residuals.begin() + 1, value_residuals.begin() + 6) ==
              std::vector<int32_t>{1, 3, 5, 7, 9});
    }
    // Hostile residuals that would leave ±2^40 are refused, not wrapped: at the largest residual,
    // constant velocity leaves the range within a few hundred frames, the frame before within 512.
    value_residuals.assign(1000 * modes * 3, INT32_MAX);
    REQUIRE_FALSE(reconstruct_mode_values(value_residuals, modes, by_mode, values_back));
  }
}

TEST_CASE("mode coefficients kept as int16, int32 or double add exactly the same amounts", "[modes]") {
  const uint32_t vertices = 7, modes = 3;
  const std::vector<double> values = {0.5, -0.25, 1e-3, 3.0, 0.0, -7.5, 1.0 / 3, 2.0 / 3, -1.0};
  for (int64_t scale : {int64_t(1), int64_t(1) << 20, int64_t(1) << 39}) {  // int16, int32, double storage
    std::vector<int64_t> q(vertices * modes);
    for (size_t i = 0; i < q.size(); ++i) q[i] = (int64_t(i % 5) - 2) * scale + int64_t(i);
    std::vector<double> positions(vertices * 3, 1.0), expected = positions, scratch;
    for (uint32_t v = 0; v < vertices; ++v)
      for (int k = 0; k < 3; ++k) {
        double sum = 0;
        for (uint32_t i = 0; i < modes; ++i) sum += double(q[v * modes + i]) * values[3 * i + k];
        expected[3 * v + k] += sum;
      }
    ModeCoefficients coefficients;
    coefficients.assign(q, modes);
    coefficients.add_to(values.data(), positions, scratch);
    REQUIRE(positions == expected);
  }
}

TEST_CASE("a rank-2 residual is recovered by two modes to within the quantisation", "[modes]") {
  const uint32_t vertices = 200, frames = 12;
  std::vector<std::vector<double>> residuals(frames, std::vector<double>(vertices * 3));
  for (uint32_t m = 0; m < frames; ++m)
    for (uint32_t v = 0; v < vertices; ++v)
      for (int k = 0; k < 3; ++k)
        residuals[m][3 * v + k] = 0.3 * std::sin(0.05 * v) * (k + 1) * std::cos(0.4 * m) + 0.1 * std::cos(0.11 * v) * m / frames;
  auto error_after = [&](uint32_t modes) {
    QuantisedModes fit;
    const double step = 1e-4;
    ModeFitOptions options;
    options.modes = modes;
    options.coefficient_step = step;
    options.mode_step_log2 = 12;
    REQUIRE(fit_residual_modes(residuals, CoefficientOrder::input({}, vertices), {}, options, fit));
    double before = 0, after = 0;
    for (uint32_t m = 0; m < frames; ++m) {
      std::vector<double> corrected(vertices * 3, 0.0);
      std::vector<double> scaled(fit.modes * 3);
      for (size_t i = 0; i < scaled.size(); ++i) scaled[i] = double(fit.values[m * fit.modes * 3 + i]) * step / 4096;
      std::vector<double> scratch;
      ModeCoefficients coefficients;
      coefficients.assign(fit.coefficients, fit.modes);
      coefficients.add_to(scaled.data(), corrected, scratch);
      for (size_t i = 0; i < corrected.size(); ++i) {
        before += residuals[m][i] * residuals[m][i];
        after += (residuals[m][i] - corrected[i]) * (residuals[m][i] - corrected[i]);
      }
    }
    return std::sqrt(after / before);
  };
  const double one = error_after(1), two = error_after(2);
  REQUIRE(one > 0.05);   // one mode cannot hold two independent ones
  REQUIRE(two < 0.01);   // two can, up to the 2^-12 and 1e-4 steps
  REQUIRE(error_after(0) == Approx(1.0));
}

TEST_CASE("the fit's remaining energy is the squared residual its quantised modes leave", "[modes]") {
  // Random residuals on a mesh strip, a few vertices fixed, so that the prediction, the dead zone
  // and the fixed rows all take part.
  const uint32_t vertices = 300, frames = 9;
  uint64_t state = 7;
  auto uniform = [&] { return double(splitmix64_next(state) >> 11) * 0x1.0p-53; };
  std::vector<std::vector<double>> residuals(frames, std::vector<double>(vertices * 3));
  for (uint32_t m = 0; m < frames; ++m)
    for (uint32_t v = 0; v < vertices; ++v)
      for (int k = 0; k < 3; ++k)
        residuals[m][3 * v + k] = 0.02 * std::sin(0.07 * v + k) * std::cos(0.5 * m) + 1e-3 * (uniform() - 0.5);
  std::vector<uint32_t> faces;
  for (uint32_t v = 0; v + 2 < vertices; ++v) faces.insert(faces.end(), {v, v + 1, v + 2});
  const std::vector<uint32_t> fixed = {0, 150, 299};
  ModeFitOptions options;
  options.modes = 12;
  options.coefficient_step = 1e-4;
  options.mode_step_log2 = 9;
  options.dead_zone = 0.3;
  ResidualModeFit fit;
  REQUIRE(fit.fit(residuals, fixed, vertices, options));
  REQUIRE(fit.modes() >= 4);
  for (const CoefficientOrder& order :
       {CoefficientOrder::input(faces, vertices), CoefficientOrder::depth_first(faces, vertices)})
  for (uint32_t r : {0u, 1u, 3u, fit.modes()}) {
    QuantisedModes modes;
    REQUIRE(fit.quantise(r, order, options, modes));
    // Directly: each vertex's residual trajectory minus Σᵢ cᵢ(v)·bᵢ(t), over the vertices not fixed.
    double direct = 0;
    for (uint32_t m = 0; m < frames; ++m)
      for (uint32_t v = 0; v < vertices; ++v) {
        if (std::find(fixed.begin(), fixed.end(), v) != fixed.end()) continue;
        for (int k = 0; k < 3; ++k) {
          double corrected = residuals[m][3 * v + k];
          for (uint32_t i = 0; i < modes.modes; ++i)
            corrected -= double(modes.coefficients[size_t(v) * modes.modes + i]) * options.coefficient_step *
                         std::ldexp(double(modes.values[(m * modes.modes + i) * 3 + k]), -options.mode_step_log2);
          direct += corrected * corrected;
        }
      }
    REQUIRE(fit.remaining_energy(modes, options.coefficient_step) == Approx(direct).epsilon(1e-9));
    if (r == 0) REQUIRE(fit.energy() == Approx(direct).epsilon(1e-12));
  }
}

TEST_CASE("residual modes cut the sample's error, and cost bytes only when enabled", "[modes]") {
  EncoderOptions options;
  options.gop_length = 20;
  PartSizes with_sizes, without_sizes;
  std::vector<uint8_t> with = test::encode_sample(options, 40, &with_sizes);
  options.residual_modes = 0;
  std::vector<uint8_t> without = test::encode_sample(options, 40, &without_sizes);
  REQUIRE(with_sizes.modes > 0);
  REQUIRE(without_sizes.modes == 0);
  REQUIRE(with_sizes.total() == with.size());

  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  sequence.files.resize(40);
  auto kg_of = [&](const std::vector<uint8_t>& bytes) {
    return app::measure_decoded_file(bytes, "sample", app::mesh_frame_source(sequence), sequence.faces,
                                     sequence.vertex_count, 40)
        .kg_percent;
  };
  const double kg_with = kg_of(with), kg_without = kg_of(without);
  INFO("KG with modes " << kg_with << " %, without " << kg_without << " %");
  REQUIRE(kg_with < 0.8 * kg_without);
}

TEST_CASE("a GOP that is shorter or longer than its residual modes is rejected", "[modes]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  // KEYF INTF INTF, KEYF INTF INTF: the GOPs' INTGs (1.6) sent as INTFs, one chunk per frame.
  std::vector<uint8_t> bytes = test::with_intermediate_frames(test::encode_sample(options, 6));
  test::DecodeOutcome whole = test::decode_whole(bytes);
  REQUIRE(whole.ended);
  REQUIRE(whole.frames == 6);
  // Chunks (1.3): SEQH CONK KEYF RMOD INTF INTF KEYF RMOD INTF INTF sidx FEND. Drop the first GOP's last INTF.
  std::vector<uint8_t> shorter = test::rewrite_chunks(bytes, [](size_t index, format::Chunk&) { return index != 5; });
  test::DecodeOutcome o = test::decode_whole(shorter);
  REQUIRE(o.error.find("the GOP ends before the frames its residual modes cover") != std::string::npos);
  REQUIRE(o.frames == 2);
  // A first key frame whose modes cover one frame fewer than its GOP holds.
  std::vector<uint8_t> longer = test::rewrite_chunks(bytes, [](size_t index, format::Chunk& chunk) {
    if (index != 3) return true;
    REQUIRE(chunk.type == format::kResidualModesChunk);
    format::SequenceHeader header;
    header.vertex_count = 2904;
    header.face_count = 5804;
    header.frame_count = 6;
    format::ResidualModesChunk modes;
    modes.split_coefficients = true;  // the layout 1.6 encoders write (KEYF flag bit 3)
    std::string message;
    REQUIRE(format::parse(chunk.payload, header, format::DecodeLimits{}, modes, message));
    REQUIRE(modes.modes.mode_frames == 2);
    modes.modes.mode_frames = 1;
    modes.modes.mode_value_residuals.resize(modes.modes.mode_count * 3);
    chunk.payload = format::serialize(modes);
    return true;
  });
  o = test::decode_whole(longer);
  REQUIRE(o.error.find("more intermediate frames than the key frame's residual modes cover") != std::string::npos);
  REQUIRE(o.frames == 2);
}
