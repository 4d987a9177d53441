// Conformance vectors (tests/vectors/MANIFEST): files written by format 1.0 that must keep
// decoding to the same frames. The hash is FNV-1a-64 over the decoded float32 little-endian stream
// of the reference (CHOLMOD) decoder; tests/vectors/reference holds that stream, so that a build
// with another solver backend is checked to within 1e-5 of the mean edge length instead.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <sstream>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "bitstream/zstd_block.h"
#include "codec/decoder/sequence_decoder.h"
#include <cmath>

using namespace ltmc;

TEST_CASE("conformance vectors decode to their recorded frames", "[vectors]") {
  std::ifstream manifest(std::string(LTMC_VECTORS_DIR) + "/MANIFEST");
  REQUIRE(manifest);
  std::string line;
  int checked = 0;
  while (std::getline(manifest, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name, hash_text;
    uint32_t frames = 0;
    fields >> name >> frames >> hash_text;
    INFO(name);
    std::vector<uint8_t> bytes = app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/" + name);
    MemorySource source(bytes.data(), bytes.size());
    SequenceDecoder decoder(source);
    std::vector<uint8_t> packed = app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/reference/" +
                                                       name.substr(0, name.size() - 5) + ".raw.zst");
    std::vector<uint8_t> reference_bytes;
    std::string error;
    REQUIRE(zstd_decompress_block(packed.data(), packed.size(), size_t(1) << 30, reference_bytes, error));
    std::vector<float> reference(reference_bytes.size() / 4);
    std::memcpy(reference.data(), reference_bytes.data(), reference.size() * 4);  // little-endian hosts
    std::vector<float> xyz;
    uint64_t hash = 0xcbf29ce484222325ull;
    uint32_t decoded = 0;
    double worst = 0, edge_sum = 0;
    size_t edges = 0;
    while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) {
      REQUIRE(reference.size() >= (decoded + 1) * xyz.size());
      const float* expected = &reference[decoded * xyz.size()];
      for (size_t i = 0; i < xyz.size(); ++i) worst = std::max(worst, double(std::fabs(xyz[i] - expected[i])));
      const auto& faces = decoder.faces();
      for (size_t f = 0; f < faces.size(); ++f) {
        uint32_t a = faces[f], b = faces[f - f % 3 + (f + 1) % 3];
        double d = 0;
        for (int k = 0; k < 3; ++k) d += double(expected[3 * a + k] - expected[3 * b + k]) * (expected[3 * a + k] - expected[3 * b + k]);
        edge_sum += std::sqrt(d);
        ++edges;
      }
      for (float v : xyz) {
        uint32_t bits;
        std::memcpy(&bits, &v, 4);
        for (int b = 0; b < 4; ++b) hash = (hash ^ ((bits >> (8 * b)) & 0xFF)) * 0x100000001b3ull;
      }
      ++decoded;
    }
    INFO(decoder.error());
    REQUIRE(decoder.error().empty());
    REQUIRE(decoded == frames);
    REQUIRE(reference.size() == decoded * xyz.size());
    REQUIRE(worst <= 1e-5 * edge_sum / double(edges));
    if (LTMC_SOLVER_IS_CHOLMOD) REQUIRE(hash == std::stoull(hash_text, nullptr, 16));
    ++checked;
  }
  REQUIRE(checked >= 6);
}

// Texture coordinates are exact (spec §3.2a): a vector with reference/NAME.uv.raw.zst must give
// those u v per corner of its faces, bit for bit; every other vector has none.
TEST_CASE("conformance vectors give their recorded texture coordinates, or none", "[vectors][uv]") {
  std::ifstream manifest(std::string(LTMC_VECTORS_DIR) + "/MANIFEST");
  REQUIRE(manifest);
  std::string line;
  int with_uvs = 0;
  while (std::getline(manifest, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::string name = line.substr(0, line.find(' '));
    INFO(name);
    std::vector<uint8_t> bytes = app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/" + name);
    MemorySource source(bytes.data(), bytes.size());
    SequenceDecoder decoder(source);
    REQUIRE(decoder.open());
    const std::string uv_path =
        std::string(LTMC_VECTORS_DIR) + "/reference/" + name.substr(0, name.size() - 5) + ".uv.raw.zst";
    std::ifstream probe(uv_path);
    if (!probe) {
      CHECK(decoder.texture_coordinates() == nullptr);
      continue;
    }
    std::vector<uint8_t> packed = app::read_whole_file(uv_path), expected;
    std::string error;
    REQUIRE(zstd_decompress_block(packed.data(), packed.size(), size_t(1) << 30, expected, error));
    const format::TextureCoordinatesChunk* uvs = decoder.texture_coordinates();
    REQUIRE(uvs != nullptr);
    REQUIRE(uvs->corners.size() == decoder.faces().size());
    std::vector<float> per_corner;
    for (uint32_t e : uvs->corners) per_corner.insert(per_corner.end(), {uvs->u(e), uvs->v(e)});
    REQUIRE(expected.size() == per_corner.size() * 4);
    CHECK(std::memcmp(expected.data(), per_corner.data(), expected.size()) == 0);  // little-endian hosts
    ++with_uvs;
  }
  REQUIRE(with_uvs >= 1);
}
