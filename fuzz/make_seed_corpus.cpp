// Writes the fuzz seed corpora: small valid .ltmc files made by the encoder, for chunk_reader (as
// they are) and decoder (after the 8 bytes that seed its piece sizes), and random byte strings for
// roundtrip and encoder. Deterministic. Usage: fuzz_make_seed_corpus <corpus dir>   (e.g. fuzz/corpus)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "codec/encoder/sequence_encoder.h"
#include "codec/encoder/splitmix64.h"

namespace {

using namespace ltmc;

struct Mesh {
  std::vector<double> positions;  // rest pose, 3 per vertex
  std::vector<uint32_t> faces;
  uint32_t vertex_count() const { return uint32_t(positions.size() / 3); }
};

// An n×n vertex grid in the xy plane, two triangles per cell.
Mesh grid(uint32_t n, double size, double x0 = 0) {
  Mesh m;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x)
      m.positions.insert(m.positions.end(), {x0 + size * x / (n - 1), size * y / (n - 1), 0.0});
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      uint32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      m.faces.insert(m.faces.end(), {a, b, d, a, d, c});
    }
  return m;
}

// An icosahedron with every triangle split in four once: 42 vertices, 80 faces, on the unit sphere.
Mesh icosphere() {
  Mesh m;
  const double t = (1 + std::sqrt(5.0)) / 2;
  const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  auto add = [&](double x, double y, double z) {
    double r = std::sqrt(x * x + y * y + z * z);
    m.positions.insert(m.positions.end(), {x / r, y / r, z / r});
    return m.vertex_count() - 1;
  };
  for (const auto& p : v) add(p[0], p[1], p[2]);
  const uint32_t f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  std::vector<std::vector<uint32_t>> middle(12, std::vector<uint32_t>(12, UINT32_MAX));
  auto mid = [&](uint32_t a, uint32_t b) {
    uint32_t& slot = middle[std::min(a, b)][std::max(a, b)];
    if (slot == UINT32_MAX) {
      const double* p = &m.positions[3 * a];
      const double* q = &m.positions[3 * b];
      slot = add(p[0] + q[0], p[1] + q[1], p[2] + q[2]);
    }
    return slot;
  };
  for (const auto& tri : f) {
    uint32_t a = tri[0], b = tri[1], c = tri[2], ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    m.faces.insert(m.faces.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
  }
  return m;
}

using Deform = void (*)(const std::vector<double>& rest, uint32_t frame, std::vector<double>& out);

void wave(const std::vector<double>& rest, uint32_t t, std::vector<double>& out) {
  out = rest;
  for (size_t i = 0; i < out.size(); i += 3) out[i + 2] = 0.3 * std::sin(1.5 * rest[i] + 0.7 * t);
}

void twist(const std::vector<double>& rest, uint32_t t, std::vector<double>& out) {
  out = rest;
  for (size_t i = 0; i < out.size(); i += 3) {
    double angle = 0.25 * t * rest[i + 2];
    double c = std::cos(angle), s = std::sin(angle);
    out[i] = c * rest[i] - s * rest[i + 1];
    out[i + 1] = s * rest[i] + c * rest[i + 1];
  }
}

void bend_and_slide(const std::vector<double>& rest, uint32_t t, std::vector<double>& out) {
  out = rest;
  for (size_t i = 0; i < out.size(); i += 3) {
    out[i] += 0.1 * t;
    out[i + 2] = 0.05 * t * rest[i] * rest[i];
  }
}

bool write_file(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.string().c_str());
    return false;
  }
  std::printf("%s: %zu bytes\n", path.string().c_str(), bytes.size());
  return true;
}

struct Seed {
  const char* name;
  Mesh mesh;
  Deform deform;
  uint32_t frames, gop, clusters;
  bool labels_per_gop;
  uint64_t piece_seed;  // the decoder target's first 8 bytes; the top bit picks its push order
  bool textured = false;  // texture coordinates (format 1.5): a planar projection with a seam
};

// u v per corner: x and y of the rest pose, u moved by 1 on the faces right of the middle, so
// that the vertices between the halves are on a seam.
std::vector<double> projected_with_seam(const Mesh& mesh) {
  double middle = 0;
  for (size_t i = 0; i < mesh.vertex_count(); ++i) middle += mesh.positions[3 * i] / double(mesh.vertex_count());
  std::vector<double> uvs;
  for (size_t f = 0; f < mesh.faces.size() / 3; ++f) {
    double centroid = 0;
    for (int k = 0; k < 3; ++k) centroid += mesh.positions[3 * mesh.faces[3 * f + k]] / 3;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.faces[3 * f + k];
      uvs.push_back(mesh.positions[3 * v] + (centroid > middle ? 1.0 : 0.0));
      uvs.push_back(mesh.positions[3 * v + 1]);
    }
  }
  return uvs;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus dir>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path root(argv[1]);
  for (const char* target : {"chunk_reader", "decoder", "roundtrip", "encoder"}) std::filesystem::create_directories(root / target);

  // A grid with a face repeating a corner, a zero-area face and an unused vertex: skipped faces
  // and loose positions in the key frames.
  Mesh awkward = grid(5, 2.0);
  awkward.positions.insert(awkward.positions.end(), {1.0, 1.0, 1.0});  // unused vertex 25
  awkward.faces.insert(awkward.faces.end(), {0, 0, 6, 0, 1, 2});        // repeated corner; collinear
  Mesh two_parts = grid(4, 1.0);
  Mesh second = grid(4, 1.0, 2.0);
  for (uint32_t& v : second.faces) v += two_parts.vertex_count();
  two_parts.positions.insert(two_parts.positions.end(), second.positions.begin(), second.positions.end());
  two_parts.faces.insert(two_parts.faces.end(), second.faces.begin(), second.faces.end());

  const std::vector<Seed> seeds = {
      {"grid_wave_gop3", grid(6, 3.0), wave, 5, 3, 4, true, 0x0123456789ABCDEFull},
      {"icosphere_twist_per_frame_labels", icosphere(), twist, 6, 4, 8, false, 0x0000000000000000ull},
      {"awkward_faces_gop2", awkward, bend_and_slide, 4, 2, 3, true, 0xFFFFFFFFFFFFFFFFull},
      {"two_parts_all_key_frames", two_parts, wave, 3, 1, 2, true, 0x1111111111111111ull},
      {"grid_single_frame", grid(5, 1.0), wave, 1, 1, 1, true, 0x8000000000000001ull},
      {"grid_wave_uv_seam", grid(6, 3.0), wave, 5, 3, 4, true, 0x2222222222222222ull, true},
  };
  bool ok = true;
  for (const Seed& seed : seeds) {
    EncoderOptions options;
    options.gop_length = seed.gop;
    options.clusters = seed.clusters;
    options.labels_per_gop = seed.labels_per_gop;
    options.key_frame_qp = 11;
    options.extra_anchors = 2;
    if (seed.textured) options.texture_coordinates = std::make_shared<const std::vector<double>>(projected_with_seam(seed.mesh));
    const Seed* s = &seed;
    FrameSource source = [s](uint32_t index, std::vector<double>& positions, std::string&) {
      s->deform(s->mesh.positions, index, positions);
      return true;
    };
    std::vector<uint8_t> file;
    PartSizes sizes;
    std::string error;
    if (!encode_sequence(options, seed.mesh.faces, seed.mesh.vertex_count(), seed.frames, source, file, sizes, error)) {
      std::fprintf(stderr, "%s: %s\n", seed.name, error.c_str());
      ok = false;
      continue;
    }
    // Named after the format version they were written in (the file header's minor version), so
    // that regenerating adds the new layout's seeds and keeps the older ones (their decoders'
    // paths stay fuzzed).
    const std::string file_name = std::string(seed.name) + "_v1_" + std::to_string(file[10] | file[11] << 8) + ".bin";
    ok &= write_file(root / "chunk_reader" / file_name, file);
    std::vector<uint8_t> prefixed;
    for (int i = 0; i < 8; ++i) prefixed.push_back(uint8_t(seed.piece_seed >> (8 * i)));
    prefixed.insert(prefixed.end(), file.begin(), file.end());
    ok &= write_file(root / "decoder" / file_name, prefixed);
  }

  uint64_t state = 0x4C544D43;
  for (size_t size : {64, 128, 256, 384, 512}) {
    std::vector<uint8_t> bytes(size);
    for (uint8_t& b : bytes) b = uint8_t(splitmix64_next(state));
    ok &= write_file(root / "roundtrip" / ("random_" + std::to_string(size) + ".bin"), bytes);
  }
  // The encoder's C API target reads settings, mesh and frames from any bytes: random ones, the
  // rest of its corpus being what libFuzzer found (merged into corpus/encoder).
  for (size_t size : {32, 96, 192, 320}) {
    std::vector<uint8_t> bytes(size);
    for (uint8_t& b : bytes) b = uint8_t(splitmix64_next(state));
    ok &= write_file(root / "encoder" / ("random_" + std::to_string(size) + ".bin"), bytes);
  }
  return ok ? 0 : 1;
}
