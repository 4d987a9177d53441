// The vertex map coded by Draco's neighbours (format 1.6, spec §3.3): the code gives back the map,
// loose and coincident vertices included, and a decoder refuses a code that names no point.
#include <catch2/catch.hpp>

#include "chunk_edit.h"
#include "codec/common/key_frame_decoding.h"
#include "codec/common/vertex_map_neighbours.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "app_common.h"
#include "format/key_frame_chunk.h"
#include "mesh_file.h"
#include "test_files.h"

using namespace ltmc;

namespace {

// A grid of n × n points in rows, two triangles per cell.
std::vector<uint32_t> grid_faces(uint32_t n) {
  std::vector<uint32_t> faces;
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const uint32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      faces.insert(faces.end(), {a, b, d, a, d, c});
    }
  return faces;
}

}  // namespace

TEST_CASE("a vertex map by neighbours gives back the map, with loose and coincident vertices", "[vertex_map]") {
  const uint32_t n = 8, points = n * n;
  const std::vector<uint32_t> faces = grid_faces(n);
  // The input walks the grid by columns (so every step is to a neighbour), with a loose vertex, a
  // second vertex on an already named point, and a jump back to the start at the end.
  std::vector<uint32_t> map;
  for (uint32_t x = 0; x < n; ++x)
    for (uint32_t y = 0; y < n; ++y) map.push_back(y * n + x + 1);
  map.insert(map.begin() + 10, 0);       // loose
  map.insert(map.begin() + 20, map[15]);  // coincident with vertex 15
  map.push_back(1);
  const format::VertexMapNeighbourCode code = code_vertex_map_by_neighbours(map, faces, points);
  REQUIRE(code.symbols.size() == map.size());
  size_t zeros = 0;
  for (uint32_t s : code.symbols) zeros += s == 0;
  CHECK(code.escapes.size() == zeros);
  // The first vertex, the loose one, the coincident one, the last and the first step to a new
  // column at most are escapes; every other entry is a candidate.
  CHECK(zeros <= 4 + n);
  std::vector<uint32_t> back;
  std::string error;
  REQUIRE(vertex_map_from_neighbours(code, faces, points, back, error));
  CHECK(back == map);
}

TEST_CASE("R13: a neighbour symbol past its candidates, an escape off the points or the wrong escape count is refused",
          "[vertex_map]") {
  const uint32_t n = 4, points = n * n;
  const std::vector<uint32_t> faces = grid_faces(n);
  std::vector<uint32_t> map(points);
  for (uint32_t i = 0; i < points; ++i) map[i] = i + 1;
  const format::VertexMapNeighbourCode code = code_vertex_map_by_neighbours(map, faces, points);
  std::vector<uint32_t> back;
  std::string error;
  REQUIRE(vertex_map_from_neighbours(code, faces, points, back, error));
  {
    format::VertexMapNeighbourCode bad = code;
    bad.symbols[1] = 1000;  // point 0's neighbours are far fewer
    REQUIRE_FALSE(vertex_map_from_neighbours(bad, faces, points, back, error));
    CHECK(error.find("past its candidate list") != std::string::npos);
  }
  {
    format::VertexMapNeighbourCode bad = code;
    bad.escapes[0] = int32_t(points) + 1;  // the first entry is an escape from 0: past the points
    REQUIRE_FALSE(vertex_map_from_neighbours(bad, faces, points, back, error));
    CHECK(error.find("out of range") != std::string::npos);
    bad.escapes[0] = -1;
    REQUIRE_FALSE(vertex_map_from_neighbours(bad, faces, points, back, error));
  }
  {
    format::VertexMapNeighbourCode bad = code;
    bad.escapes.push_back(0);
    REQUIRE_FALSE(vertex_map_from_neighbours(bad, faces, points, back, error));
    bad.escapes.clear();
    REQUIRE_FALSE(vertex_map_from_neighbours(bad, faces, points, back, error));
  }
}

TEST_CASE("the encoder codes the map by neighbours where smaller, as a 1.8 file whose frames are the deltas' ones",
          "[vertex_map]") {
  EncoderOptions options;
  options.gop_length = 3;
  const std::vector<uint8_t> bytes = test::encode_sample(options, 6);
  std::string error;
  REQUIRE(uint16_t(bytes[format::kMinorVersionOffset] | bytes[format::kMinorVersionOffset + 1] << 8) == 8);
  // The same file with its maps as 1.4 deltas, as a 1.4 file: smaller by neighbours, same frames.
  size_t maps_by_neighbours = 0;
  std::vector<format::Chunk> chunks = test::chunks_of(bytes);
  format::SequenceHeader header;
  for (format::Chunk& chunk : chunks) {
    if (chunk.type == format::kSequenceHeaderChunk) REQUIRE(format::parse(chunk.payload, format::DecodeLimits{}, header, error));
    if (chunk.type != format::kKeyFrameChunk) continue;
    format::KeyFrameChunk key;
    REQUIRE(format::parse(chunk.payload, header, format::DecodeLimits{}, key, error));
    if (!key.vertex_map_by_neighbours) continue;
    ++maps_by_neighbours;
    REQUIRE(key_frame_vertex_map(key, header.face_count, key.vertex_map, error));
    key.vertex_map_by_neighbours = false;
    key.vertex_map_as_deltas = true;
    const std::vector<uint8_t> as_deltas = format::serialize(key);
    CHECK(as_deltas.size() > chunk.payload.size());
    chunk.payload = as_deltas;
  }
  CHECK(maps_by_neighbours == 1);  // the second key frame has the same map, and leaves it out
  const std::vector<std::vector<float>> frames = test::decoded_frames(bytes);
  CHECK(frames.size() == 6);
  CHECK(test::decoded_frames(test::file_of(chunks, 4)) == frames);
}

TEST_CASE("seek after a key frame whose map is coded by neighbours gives the frames of a sequential decode",
          "[vertex_map]") {
  EncoderOptions options;
  options.gop_length = 4;
  const std::vector<uint8_t> bytes = test::encode_sample(options, 8);
  const std::vector<std::vector<float>> frames = test::decoded_frames(bytes);
  REQUIRE(frames.size() == 8);
  for (uint32_t target : {6u, 1u}) {
    MemorySource input(bytes.data(), bytes.size());
    SequenceDecoder decoder(input);
    REQUIRE(decoder.seek(target));
    std::vector<float> xyz;
    REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);
    REQUIRE(xyz == frames[target]);
  }
}
