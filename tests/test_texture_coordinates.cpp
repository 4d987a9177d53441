// Texture coordinates (format 1.5, TEXC): the chunk, OBJ input and output, the encoder's checks,
// the decoder's C API, on a textured sequence made from the bundled sample.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <map>

#include "app_common.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/texture_coordinates_chunk.h"
#include "ltmc/ltmc.h"
#include "mesh_file.h"
#include "chunk_edit.h"
#include "temp_dir.h"
#include "test_files.h"

using namespace ltmc;
namespace fs = std::filesystem;
using ltmc::test::TempDir;
using ltmc::test::write_file;

namespace {

// The sample's first frame projected onto x and y, scaled into [0, 0.5) × [0, 1); the faces whose
// centroid has x above the middle take u + 0.5 instead: every vertex between the halves is on a
// seam. Returns 2 values per corner of `faces`.
std::vector<double> projected_with_seam(const std::vector<double>& positions, const std::vector<uint32_t>& faces,
                                        size_t* seam_vertices = nullptr) {
  double low[2] = {1e300, 1e300}, high[2] = {-1e300, -1e300};
  for (size_t i = 0; i < positions.size() / 3; ++i)
    for (int a = 0; a < 2; ++a)
      low[a] = std::min(low[a], positions[3 * i + a]), high[a] = std::max(high[a], positions[3 * i + a]);
  const double span = std::max(high[0] - low[0], high[1] - low[1]);
  std::vector<double> uvs;
  std::vector<uint8_t> side(positions.size() / 3, 0);
  for (size_t f = 0; f < faces.size() / 3; ++f) {
    double centroid = 0;
    for (int k = 0; k < 3; ++k) centroid += positions[3 * faces[3 * f + k]] / 3;
    const bool upper = centroid > (low[0] + high[0]) / 2;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = faces[3 * f + k];
      side[v] |= upper ? 2 : 1;
      uvs.push_back((positions[3 * v] - low[0]) / span * 0.499 + (upper ? 0.5 : 0.0));
      uvs.push_back((positions[3 * v + 1] - low[1]) / span * 0.999);
    }
  }
  if (seam_vertices) *seam_vertices = size_t(std::count(side.begin(), side.end(), 3));
  return uvs;
}

// A face's key for matching faces given in another order or from another corner: its corners
// from the lowest vertex on, in cyclic order.
std::array<uint32_t, 3> cyclic_key(const uint32_t* f, int* rotation = nullptr) {
  const int r = f[0] <= f[1] && f[0] <= f[2] ? 0 : f[1] <= f[2] ? 1 : 2;
  if (rotation) *rotation = r;
  return {f[r], f[(r + 1) % 3], f[(r + 2) % 3]};
}

struct DecodedUvs {
  std::vector<uint32_t> faces;
  std::vector<float> uv;
  std::vector<uint32_t> corners;
};

DecodedUvs decode_uvs(const std::vector<uint8_t>& bytes) {
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  DecodedUvs out;
  out.faces.resize(3 * size_t(info.face_count));
  out.uv.resize(2 * size_t(info.uv_count));
  out.corners.resize(3 * size_t(info.face_count));
  REQUIRE(info.uv_count > 0);
  REQUIRE(ltmc_decoder_get_faces(d, out.faces.data(), out.faces.size()) == LTMC_OK);
  REQUIRE(ltmc_decoder_get_uvs(d, out.uv.data(), out.uv.size()) == LTMC_OK);
  REQUIRE(ltmc_decoder_get_uv_indices(d, out.corners.data(), out.corners.size()) == LTMC_OK);
  ltmc_decoder_close(d);
  return out;
}

// The largest difference, over every corner, between the input's coordinates and the decoded
// ones, the faces matched by their vertices.
double largest_uv_error(const std::vector<uint32_t>& input_faces, const std::vector<double>& corner_uvs,
                        const DecodedUvs& decoded) {
  std::map<std::array<uint32_t, 3>, std::vector<size_t>> input_by_key;
  for (size_t f = 0; f < input_faces.size() / 3; ++f) input_by_key[cyclic_key(&input_faces[3 * f])].push_back(f);
  double largest = 0;
  REQUIRE(decoded.faces.size() == input_faces.size());
  for (size_t j = 0; j < decoded.faces.size() / 3; ++j) {
    int r_file = 0;
    auto& candidates = input_by_key[cyclic_key(&decoded.faces[3 * j], &r_file)];
    REQUIRE_FALSE(candidates.empty());
    const size_t f = candidates.back();
    candidates.pop_back();
    int r_input = 0;
    cyclic_key(&input_faces[3 * f], &r_input);
    for (int k = 0; k < 3; ++k) {
      const size_t file_corner = 3 * j + (r_file + k) % 3, input_corner = 3 * f + (r_input + k) % 3;
      const uint32_t e = decoded.corners[file_corner];
      largest = std::max({largest, std::fabs(decoded.uv[2 * e] - corner_uvs[2 * input_corner]),
                          std::fabs(decoded.uv[2 * e + 1] - corner_uvs[2 * input_corner + 1])});
    }
  }
  return largest;
}

std::vector<uint8_t> encode_textured_sample(EncoderOptions options, uint32_t frames, std::vector<uint32_t>& faces,
                                            std::vector<double>& corner_uvs, size_t* seam_vertices = nullptr) {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  sequence.files.resize(frames);
  const meshio::MeshData first = meshio::read_mesh(sequence.files[0]);
  faces = sequence.faces;
  corner_uvs = projected_with_seam(first.positions, faces, seam_vertices);
  options.texture_coordinates = std::make_shared<const std::vector<double>>(corner_uvs);
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  std::string error;
  const bool ok = encode_sequence(options, sequence.faces, sequence.vertex_count, frames,
                                  app::mesh_frame_source(sequence), bytes, sizes, error);
  INFO(error);
  REQUIRE(ok);
  REQUIRE(sizes.texture_coordinates > 0);
  return bytes;
}

// A chunk over the faces (0 1 2) (0 2 3): vertex 0 and 2 on a seam, each with two entries.
std::vector<uint32_t> two_faces() { return {0, 1, 2, 0, 2, 3}; }
format::TextureCoordinatesChunk seam_chunk() {
  format::TextureCoordinatesChunk chunk;
  chunk.bits = 10;
  chunk.minimum[0] = -0.25;
  chunk.minimum[1] = 0.5;
  chunk.step[0] = 1.0 / 1023;
  chunk.step[1] = 0.5 / 1023;
  chunk.values = {0, 0, 1023, 0, 1023, 1023, 5, 6, 900, 901, 7, 1023};
  chunk.corners = {0, 1, 2, 3, 4, 5};
  return chunk;
}

}  // namespace

TEST_CASE("TEXC round trips a table with a seam, and parses to the same coordinates per corner", "[uv][format]") {
  const format::TextureCoordinatesChunk chunk = seam_chunk();
  const std::vector<uint8_t> payload = format::serialize(chunk, two_faces());
  format::TextureCoordinatesChunk back;
  std::string error;
  REQUIRE(format::parse_texture_coordinates(payload, two_faces(), 4, back, error));
  REQUIRE(back.bits == chunk.bits);
  REQUIRE(back.corners.size() == 6);
  for (size_t c = 0; c < 6; ++c) {
    CHECK(back.u(back.corners[c]) == chunk.u(chunk.corners[c]));
    CHECK(back.v(back.corners[c]) == chunk.v(chunk.corners[c]));
  }
  // Vertices 0 and 2 each made two entries: a seam is kept, not merged.
  CHECK(back.entry_count() == 6);
}

TEST_CASE("TEXC gives each vertex its own entry when corners of two vertices share one", "[uv][format]") {
  format::TextureCoordinatesChunk chunk = seam_chunk();
  chunk.corners = {0, 0, 0, 0, 0, 0};  // every corner on entry 0
  const std::vector<uint8_t> payload = format::serialize(chunk, two_faces());
  format::TextureCoordinatesChunk back;
  std::string error;
  REQUIRE(format::parse_texture_coordinates(payload, two_faces(), 4, back, error));
  CHECK(back.entry_count() == 4);  // one per vertex
  for (uint32_t e : back.corners) CHECK(back.u(e) == chunk.u(0));
}

TEST_CASE("R20: TEXC with bad fields, cut short or with bytes after is rejected", "[uv][format]") {
  const std::vector<uint8_t> good = format::serialize(seam_chunk(), two_faces());
  format::TextureCoordinatesChunk back;
  std::string error;
  auto rejected = [&](std::vector<uint8_t> payload) {
    return !format::parse_texture_coordinates(payload, two_faces(), 4, back, error);
  };
  std::vector<uint8_t> bad = good;
  bad[0] = 1;  // a reserved flag
  CHECK(rejected(bad));
  bad = good;
  bad[1] = 0;  // 0 bits
  CHECK(rejected(bad));
  bad = good;
  bad[1] = 25;
  CHECK(rejected(bad));
  bad = good;
  for (int i = 0; i < 8; ++i) bad[2 + 16 + i] = 0;  // u_step 0
  CHECK(rejected(bad));
  bad = good;
  bad.push_back(0);
  CHECK(rejected(bad));
  for (size_t n = 0; n < good.size(); ++n) CHECK(rejected(std::vector<uint8_t>(good.begin(), good.begin() + n)));
  // Faces on a vertex past the count.
  CHECK_FALSE(format::parse_texture_coordinates(good, {0, 1, 2, 0, 2, 9}, 4, back, error));
  REQUIRE(format::parse_texture_coordinates(good, two_faces(), 4, back, error));
}

TEST_CASE("OBJ: vt with f v/vt, negative indices and polygons fanned like the positions", "[uv][meshio]") {
  TempDir dir;
  const std::string path = dir.file("quad.obj");
  write_file(path,
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5\n"
             "f 1/1 2/2 3/3 4/4\n"
             "f -4/-1/1 -2/-3 -1/-2\n");
  const meshio::MeshData m = meshio::read_mesh(path);
  REQUIRE(m.faces == std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 2, 3});
  CHECK(m.corner_uvs == std::vector<double>{0, 0, 1, 0, 1, 1, /**/ 0, 0, 1, 1, 0, 1, /**/ 0.5, 0, 1, 1, 0, 1});
}

TEST_CASE("OBJ: a texture coordinate that is not finite or a vt index out of range is refused", "[uv][meshio]") {
  TempDir dir;
  const std::string nan_path = dir.file("nan.obj");
  write_file(nan_path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt nan 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  REQUIRE_THROWS_WITH(meshio::read_mesh(nan_path), Catch::Contains("line 4") && Catch::Contains("not finite"));
  const std::string inf_path = dir.file("inf.obj");
  write_file(inf_path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 inf\nf 1/1 2/1 3/1\n");
  REQUIRE_THROWS_WITH(meshio::read_mesh(inf_path), Catch::Contains("not finite"));
  const std::string past_path = dir.file("past.obj");
  write_file(past_path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nf 1/1 2/2 3/3\n");
  REQUIRE_THROWS_WITH(meshio::read_mesh(past_path),
                      Catch::Contains("line 6") && Catch::Contains("texture coordinate index 3 is past the 2"));
  const std::string before_path = dir.file("before.obj");
  write_file(before_path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-2 2/1 3/1\n");
  REQUIRE_THROWS_WITH(meshio::read_mesh(before_path), Catch::Contains("reaches before the first"));
}

TEST_CASE("OBJ: a frame with a seam written with its texture coordinates reads back the same", "[uv][meshio]") {
  TempDir dir;
  const std::vector<float> xyz = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<uint32_t> faces = {0, 1, 2, 0, 2, 3};
  meshio::TextureCoordinates uvs;
  uvs.uv = {0, 0, 0.5f, 0, 0.5f, 1, 0.75f, 0, 0.75f, 1, 1, 1};
  uvs.corners = {0, 1, 2, 3, 4, 5};  // vertices 0 and 2 on a seam
  const std::string path = dir.file("seam.obj");
  meshio::write_obj(path, xyz.data(), 4, faces, &uvs);
  const meshio::MeshData m = meshio::read_mesh(path);
  REQUIRE(m.faces == faces);
  REQUIRE(m.corner_uvs.size() == 12);
  for (size_t c = 0; c < 6; ++c) {
    CHECK(float(m.corner_uvs[2 * c]) == uvs.uv[2 * uvs.corners[c]]);
    CHECK(float(m.corner_uvs[2 * c + 1]) == uvs.uv[2 * uvs.corners[c] + 1]);
  }
  std::vector<float> per_vertex;
  CHECK_FALSE(meshio::texture_coordinates_per_vertex(uvs, faces, 4, per_vertex));  // the seam
  uvs.uv = {0, 0, 1, 0, 1, 1, 0, 1};
  uvs.corners = {0, 1, 2, 0, 2, 3};
  REQUIRE(meshio::texture_coordinates_per_vertex(uvs, faces, 4, per_vertex));
  CHECK(per_vertex == uvs.uv);
}

TEST_CASE("a textured sample with a seam decodes within half a quantisation step at every corner", "[uv][codec]") {
  for (const bool keep_face_order : {false, true}) {
    EncoderOptions options;
    options.gop_length = 3;
    options.clusters = 8;
    options.keep_face_order = keep_face_order;
    std::vector<uint32_t> faces;
    std::vector<double> corner_uvs;
    size_t seam_vertices = 0;
    const std::vector<uint8_t> bytes = encode_textured_sample(options, 5, faces, corner_uvs, &seam_vertices);
    REQUIRE(seam_vertices > 10);
    REQUIRE(uint16_t(bytes[10] | bytes[11] << 8) == 6);  // texture coordinates (1.5) and an INTG (1.6)
    const DecodedUvs decoded = decode_uvs(bytes);
    // The seam's vertices have two entries: more than one per vertex.
    CHECK(decoded.uv.size() / 2 >= 2904 + seam_vertices);
    double range[2] = {0, 0};
    for (int a = 0; a < 2; ++a) {
      double lo = 1e300, hi = -1e300;
      for (size_t i = a; i < corner_uvs.size(); i += 2)
        lo = std::min(lo, corner_uvs[i]), hi = std::max(hi, corner_uvs[i]);
      range[a] = hi - lo;
    }
    const double half_step = std::max(range[0], range[1]) / 4095 / 2;
    CHECK(largest_uv_error(faces, corner_uvs, decoded) <= half_step * 1.0001 + 1e-7);
    // The positions are those of the file without texture coordinates.
    EncoderOptions plain = options;
    const std::vector<uint8_t> without = test::encode_sample(plain, 5);
    REQUIRE(bytes.size() > without.size());
    REQUIRE(uint16_t(without[10] | without[11] << 8) == 6);  // an INTG (1.6), no TEXC
  }
}

TEST_CASE("finer --uv-bits give a smaller texture coordinate error", "[uv][codec]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  std::vector<uint32_t> faces;
  std::vector<double> corner_uvs;
  const double coarse =
      largest_uv_error(faces, corner_uvs, decode_uvs(encode_textured_sample(options, 3, faces, corner_uvs)));
  options.texture_coordinate_bits = 16;
  const double fine =
      largest_uv_error(faces, corner_uvs, decode_uvs(encode_textured_sample(options, 3, faces, corner_uvs)));
  CHECK(fine < coarse / 8);
}

TEST_CASE("texture coordinates give the same bytes for any number of threads", "[uv][codec]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  std::vector<uint32_t> faces;
  std::vector<double> corner_uvs;
  options.threads = 1;
  const std::vector<uint8_t> one = encode_textured_sample(options, 7, faces, corner_uvs);
  options.threads = 3;
  CHECK(encode_textured_sample(options, 7, faces, corner_uvs) == one);
}

TEST_CASE("a frame whose texture coordinates differ from the first frame's is refused, naming it", "[uv][app]") {
  TempDir dir;
  const std::string mesh =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1/1 3/2 2/3\nf 1/1 2/3 4/4\nf 2/3 3/2 4/4\nf 3/2 1/1 4/4\n";
  write_file(dir.file("1.obj"), "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n" + mesh);
  write_file(dir.file("2.obj"), "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n" + mesh);
  write_file(dir.file("3.obj"), "vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 1\n" + mesh);
  app::MeshSequence sequence = app::open_mesh_sequence(dir.path.string());
  REQUIRE(sequence.corner_uvs.size() == 24);
  FrameSource source = app::mesh_frame_source(sequence);
  std::vector<double> xyz;
  std::string error;
  CHECK(source(1, xyz, error));
  REQUIRE_FALSE(source(2, xyz, error));
  CHECK(error.find("3.obj") != std::string::npos);
  CHECK(error.find("frame 2") != std::string::npos);
  CHECK(error.find("texture coordinates differ") != std::string::npos);
  sequence.texture_coordinates_checked = false;  // ltmc-enc --uv first
  FrameSource first_only = app::mesh_frame_source(sequence);
  CHECK(first_only(2, xyz, error));
}

TEST_CASE("the encoder refuses texture coordinates that are not finite or not one per corner", "[uv][codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  EncoderOptions options;
  options.gop_length = 2;
  std::vector<double> uvs(2 * sequence.faces.size(), 0.25);
  uvs[17] = std::nan("");
  options.texture_coordinates = std::make_shared<const std::vector<double>>(uvs);
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  std::string error;
  CHECK_FALSE(encode_sequence(options, sequence.faces, sequence.vertex_count, 2, app::mesh_frame_source(sequence),
                              bytes, sizes, error));
  CHECK(error.find("not finite") != std::string::npos);
  CHECK(bytes.empty());
  uvs.assign(10, 0.25);
  options.texture_coordinates = std::make_shared<const std::vector<double>>(uvs);
  CHECK_FALSE(encode_sequence(options, sequence.faces, sequence.vertex_count, 2, app::mesh_frame_source(sequence),
                              bytes, sizes, error));
  CHECK(error.find("per face corner") != std::string::npos);
}

TEST_CASE("C API: get_uvs and get_uv_indices refuse a buffer too small, and a file without them", "[uv][c-api]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  std::vector<uint32_t> faces;
  std::vector<double> corner_uvs;
  const std::vector<uint8_t> bytes = encode_textured_sample(options, 3, faces, corner_uvs);
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  REQUIRE(info.uv_count > 0);
  std::vector<float> uv(2 * size_t(info.uv_count), -7.0f);
  CHECK(ltmc_decoder_get_uvs(d, uv.data(), uv.size() - 1) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(ltmc_decoder_error_message(d)).find("get_uvs") != std::string::npos);
  CHECK(std::all_of(uv.begin(), uv.end(), [](float x) { return x == -7.0f; }));  // nothing written
  CHECK(ltmc_decoder_get_uvs(d, nullptr, uv.size()) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(ltmc_decoder_get_uvs(d, uv.data(), uv.size()) == LTMC_OK);
  std::vector<uint32_t> corners(3 * size_t(info.face_count), 77);
  CHECK(ltmc_decoder_get_uv_indices(d, corners.data(), corners.size() - 1) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::all_of(corners.begin(), corners.end(), [](uint32_t x) { return x == 77; }));
  CHECK(ltmc_decoder_get_uv_indices(d, corners.data(), corners.size() + 5) == LTMC_OK);
  CHECK(*std::max_element(corners.begin(), corners.begin() + 3 * info.face_count) < info.uv_count);
  std::vector<float> xyz(3 * size_t(info.vertex_count));
  CHECK(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_OK);  // still usable
  ltmc_decoder_close(d);

  const std::vector<uint8_t> plain = test::encode_sample(options, 3);
  REQUIRE(ltmc_decoder_open_memory(plain.data(), plain.size(), &d) == LTMC_OK);
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  CHECK(info.uv_count == 0);
  CHECK(ltmc_decoder_get_uvs(d, uv.data(), uv.size()) == LTMC_ERROR_STATE);
  CHECK(ltmc_decoder_get_uv_indices(d, corners.data(), corners.size()) == LTMC_ERROR_STATE);
  CHECK(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_OK);
  ltmc_decoder_close(d);
}

TEST_CASE("R20: a TEXC after the connectivity, or a second one, is rejected", "[uv][decoder]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  options.keep_face_order = true;
  std::vector<uint32_t> faces;
  std::vector<double> corner_uvs;
  const std::vector<uint8_t> bytes = encode_textured_sample(options, 3, faces, corner_uvs);
  // The chunks, to put them back together in another order.
  const std::vector<format::Chunk> chunks = test::chunks_of(bytes);
  REQUIRE(chunks[1].type == format::kTextureCoordinatesChunk);
  auto file_of = [](const std::vector<format::Chunk>& list) { return test::file_of(list, 5); };
  REQUIRE(test::decode_whole(file_of(chunks)).ended);
  std::vector<format::Chunk> moved = chunks;
  std::swap(moved[1], moved[2]);  // after CONN
  test::DecodeOutcome o = test::decode_whole(file_of(moved));
  CHECK_FALSE(o.ended);
  CHECK(o.error.find("texture coordinates after the connectivity") != std::string::npos);
  std::vector<format::Chunk> twice = chunks;
  twice.insert(twice.begin() + 1, chunks[1]);
  o = test::decode_whole(file_of(twice));
  CHECK_FALSE(o.ended);
  CHECK(o.error.find("a second time") != std::string::npos);
  std::vector<format::Chunk> damaged = chunks;
  damaged[1].payload[1] = 0;  // 0 bits
  o = test::decode_whole(file_of(damaged));
  CHECK_FALSE(o.ended);
  CHECK(o.error.find("texture coordinates: bits") != std::string::npos);
}

TEST_CASE("PLY: texture coordinates per vertex (s t, u v) or per face corner (texcoord), fanned", "[uv][meshio]") {
  TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
  write_file(dir.file("st.ply"), header +
                                     "property float s\nproperty float t\nelement face 1\n"
                                     "property list uchar int vertex_indices\nend_header\n"
                                     "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n");
  meshio::MeshData m = meshio::read_mesh(dir.file("st.ply"));
  CHECK(m.corner_uvs == std::vector<double>{0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1});
  write_file(dir.file("uv.ply"), header +
                                     "property float u\nproperty float v\nelement face 1\n"
                                     "property list uchar int vertex_indices\nend_header\n"
                                     "0 0 0 0.5 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 2\n");
  m = meshio::read_mesh(dir.file("uv.ply"));
  CHECK(m.corner_uvs == std::vector<double>{0.5, 0, 1, 0, 1, 1});
  write_file(dir.file("tc.ply"), header +
                                     "element face 1\nproperty list uchar int vertex_indices\n"
                                     "property list uchar float texcoord\nend_header\n"
                                     "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 8 0 0 0.25 0 0.25 1 0 1\n");
  m = meshio::read_mesh(dir.file("tc.ply"));
  CHECK(m.corner_uvs == std::vector<double>{0, 0, 0.25, 0, 0.25, 1, 0, 0, 0.25, 1, 0, 1});
  write_file(dir.file("short.ply"), header +
                                        "element face 1\nproperty list uchar int vertex_indices\n"
                                        "property list uchar float texcoord\nend_header\n"
                                        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2 4 0 0 1 0\n");
  REQUIRE_THROWS_WITH(meshio::read_mesh(dir.file("short.ply")),
                      Catch::Contains("texcoord holds 4 values for 3 corners"));
  write_file(dir.file("nan.ply"), header +
                                      "property float s\nproperty float t\nelement face 1\n"
                                      "property list uchar int vertex_indices\nend_header\n"
                                      "0 0 0 0 0\n1 0 0 nan 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 2\n");
  REQUIRE_THROWS_WITH(meshio::read_mesh(dir.file("nan.ply")), Catch::Contains("texture coordinate is not finite"));
}

TEST_CASE("PLY: per-vertex s t written by write_ply read back the same", "[uv][meshio]") {
  TempDir dir;
  const std::vector<float> xyz = {0, 0, 0, 1, 0, 0, 1, 1, 0};
  const std::vector<float> st = {0.125f, 0.5f, 1, 0, 0.75f, 1};
  meshio::write_ply(dir.file("st.ply"), xyz.data(), 3, {0, 1, 2}, nullptr, st.data());
  const meshio::MeshData m = meshio::read_mesh(dir.file("st.ply"));
  CHECK(m.corner_uvs == std::vector<double>{0.125, 0.5, 1, 0, 0.75, 1});
}

TEST_CASE("TEXC's parser never crashes on damaged payloads, and takes only whole ones", "[uv][format]") {
  std::vector<uint32_t> faces;
  for (uint32_t j = 0; j < 40; ++j) faces.insert(faces.end(), {j % 13, (j * 7 + 1) % 13, (j * 5 + 2) % 13});
  format::TextureCoordinatesChunk chunk;
  chunk.bits = 8;
  for (uint32_t c = 0; c < faces.size(); ++c) {
    chunk.corners.push_back(c % 17);
  }
  for (uint32_t e = 0; e < 17; ++e) chunk.values.insert(chunk.values.end(), {e * 13 % 256, e * 29 % 256});
  const std::vector<uint8_t> good = format::serialize(chunk, faces);
  format::TextureCoordinatesChunk back;
  std::string error;
  REQUIRE(format::parse_texture_coordinates(good, faces, 13, back, error));
  std::mt19937 random(25);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> bad = good;
    for (int edits = 1 + int(random() % 4); edits > 0; --edits) bad[random() % bad.size()] = uint8_t(random());
    if (format::parse_texture_coordinates(bad, faces, 13, back, error)) {
      // What parses is whole: every corner on an entry of the table, every value in range.
      for (uint32_t e : back.corners) REQUIRE(e < back.entry_count());
      for (uint32_t q : back.values) REQUIRE(q < (1u << back.bits));
    } else {
      REQUIRE_FALSE(error.empty());
    }
  }
}
