// Conformance vectors (tests/vectors/MANIFEST): files written by format 1.0 that must keep
// decoding to the same frames. The hash is FNV-1a-64 over the decoded float32 little-endian stream.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <sstream>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "codec/decoder.h"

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
    std::vector<float> xyz;
    uint64_t hash = 0xcbf29ce484222325ull;
    uint32_t decoded = 0;
    while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) {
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
    REQUIRE(hash == std::stoull(hash_text, nullptr, 16));
    ++checked;
  }
  REQUIRE(checked >= 3);
}
