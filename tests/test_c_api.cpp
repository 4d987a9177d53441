// The C API (ltmc/ltmc.h), through the shared library as a player links it.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <thread>

#include "app_common.h"
#include "chunk_edit.h"
#include "codec/common/key_frame_decoding.h"
#include "format/container.h"
#include "format/sequence_header.h"
#include "ltmc/ltmc.h"

namespace {

std::vector<uint8_t> vector_file(const char* name) {
  return ltmc::app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/" + name);
}

std::vector<std::vector<float>> decode_all(ltmc_decoder* d) {
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  std::vector<std::vector<float>> frames;
  std::vector<float> xyz(size_t(info.vertex_count) * 3);
  int status;
  while ((status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK) frames.push_back(xyz);
  REQUIRE(status == LTMC_END);
  return frames;
}

// Every frame of a file held in memory, by a decoder of its own.
std::vector<std::vector<float>> frames_of(const std::vector<uint8_t>& bytes) {
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d) == LTMC_OK);
  auto frames = decode_all(d);
  ltmc_decoder_close(d);
  return frames;
}

}  // namespace

TEST_CASE("C API: memory and file decoders give the same frames and the input's faces", "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop2-k8.ltmc");
  ltmc_decoder* from_memory = nullptr;
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), &from_memory) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(from_memory, &info) == LTMC_OK);
  REQUIRE(info.vertex_count == 2904);
  REQUIRE(info.face_count == 5804);
  REQUIRE(info.frame_count == 5);
  REQUIRE(info.version_major == 1);
  REQUIRE(info.face_order == LTMC_FACE_ORDER_INPUT);  // this file carries the input's face list (CONN)
  std::vector<uint32_t> faces(size_t(info.face_count) * 3);
  REQUIRE(ltmc_decoder_get_faces(from_memory, faces.data(), faces.size()) == LTMC_OK);
  ltmc::app::MeshSequence original = ltmc::app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  REQUIRE(faces == original.faces);
  auto frames = decode_all(from_memory);
  REQUIRE(frames.size() == 5);
  ltmc_decoder_close(from_memory);

  ltmc_decoder* from_file = nullptr;
  REQUIRE(ltmc_decoder_open_file((std::string(LTMC_VECTORS_DIR) + "/pcow-5frames-gop2-k8.ltmc").c_str(), &from_file) ==
          LTMC_OK);
  REQUIRE(decode_all(from_file) == frames);
  ltmc_decoder_close(from_file);
}

TEST_CASE("C API: seek gives the frames of a sequential decode", "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop2-k8.ltmc");
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d) == LTMC_OK);
  auto frames = decode_all(d);
  std::vector<float> xyz(frames[0].size());
  for (uint32_t target : {4u, 1u, 3u, 0u}) {
    REQUIRE(ltmc_decoder_seek(d, target) == LTMC_OK);
    REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_OK);
    REQUIRE(xyz == frames[target]);
  }
  REQUIRE(ltmc_decoder_seek(d, 5) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_decoder_seek(d, 2) == LTMC_OK);  // still usable
  ltmc_decoder_close(d);
}

TEST_CASE("C API: push mode takes pieces and says when it needs more", "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop2-k8.ltmc");
  const auto expected = frames_of(bytes);

  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_push(nullptr, &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_NEED_DATA);
  std::vector<float> xyz(expected[0].size());
  std::vector<std::vector<float>> frames;
  size_t offset = 0;
  int status;
  while (true) {
    status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size());
    if (status == LTMC_OK) {
      frames.push_back(xyz);
    } else if (status == LTMC_NEED_DATA) {
      size_t n = std::min<size_t>(333, bytes.size() - offset);
      REQUIRE(ltmc_decoder_push(d, bytes.data() + offset, n) == LTMC_OK);
      offset += n;
      if (offset == bytes.size()) REQUIRE(ltmc_decoder_push_end(d) == LTMC_OK);
    } else {
      break;
    }
  }
  REQUIRE(status == LTMC_END);
  REQUIRE(frames == expected);
  REQUIRE(ltmc_decoder_seek(d, 0) == LTMC_ERROR_STATE);
  ltmc_decoder_close(d);
}

TEST_CASE("C API: bad input gives the documented negative statuses", "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("awkward-6frames-gop3-k4.ltmc");
  ltmc_decoder* d = nullptr;
  // A failed open still hands out a decoder, which carries the status and the message.
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), 0, &d) == LTMC_ERROR_NOT_LTMC);
  REQUIRE(d != nullptr);
  REQUIRE(std::string(ltmc_decoder_error_message(d)) != "");
  ltmc_info failed_info;
  REQUIRE(ltmc_decoder_get_info(d, &failed_info) == LTMC_ERROR_NOT_LTMC);
  ltmc_decoder_close(d);
  std::vector<uint8_t> other = bytes;
  other[0] = 0;
  REQUIRE(ltmc_decoder_open_memory(other.data(), other.size(), &d) == LTMC_ERROR_NOT_LTMC);
  ltmc_decoder_close(d);
  other = bytes;
  other[8] = 9;
  REQUIRE(ltmc_decoder_open_memory(other.data(), other.size(), &d) == LTMC_ERROR_VERSION);
  ltmc_decoder_close(d);
  other = bytes;
  other[10] = 3;  // a newer minor version is read, and reported
  REQUIRE(ltmc_decoder_open_memory(other.data(), other.size(), &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  REQUIRE(info.version_minor == 3);
  ltmc_decoder_close(d);
  REQUIRE(ltmc_decoder_open_file("/nonexistent/file.ltmc", &d) == LTMC_ERROR_IO);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("/nonexistent/file.ltmc") != std::string::npos);
  ltmc_decoder_close(d);
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), nullptr) == LTMC_ERROR_INVALID_ARGUMENT);

  ltmc_settings settings;
  ltmc_default_settings(&settings);
  settings.max_memory_bytes = 1000;
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_ERROR_LIMIT);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("limit") != std::string::npos);
  ltmc_decoder_close(d);

  // Damage in a frame chunk: the frames before it decode, then a sticky error with a message.
  other = bytes;
  other[other.size() - 100] ^= 0x10;
  REQUIRE(ltmc_decoder_open_memory(other.data(), other.size(), &d) == LTMC_OK);
  std::vector<float> xyz(9 * 3);
  int status;
  int frames = 0;
  while ((status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK) ++frames;
  REQUIRE(status == LTMC_ERROR_DAMAGED);
  REQUIRE(frames < 6);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("CRC") != std::string::npos);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_ERROR_DAMAGED);
  ltmc_decoder_close(d);

  other.assign(bytes.begin(), bytes.end() - 30);
  REQUIRE(ltmc_decoder_open_memory(other.data(), other.size(), &d) == LTMC_OK);
  while ((status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK) {
  }
  REQUIRE(status == LTMC_ERROR_TRUNCATED);
  ltmc_decoder_close(d);

  for (int s : {LTMC_OK, LTMC_END, LTMC_NEED_DATA, LTMC_ERROR_INVALID_ARGUMENT, LTMC_ERROR_IO, LTMC_ERROR_NOT_LTMC,
                LTMC_ERROR_VERSION, LTMC_ERROR_TRUNCATED, LTMC_ERROR_DAMAGED, LTMC_ERROR_LIMIT, LTMC_ERROR_MALFORMED,
                LTMC_ERROR_OUT_OF_MEMORY, LTMC_ERROR_STATE, LTMC_NEW_TOPOLOGY, LTMC_ERROR_TOPOLOGY_CHANGES})
    REQUIRE(std::string(ltmc_status_string(s)) != "unknown status");
}

TEST_CASE("C API: separate decoders work in separate threads at the same time", "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop2-k8.ltmc");
  const auto expected = frames_of(bytes);
  std::vector<int> same(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int pass = 0; pass < 3; ++pass) {
        ltmc_decoder* d = nullptr;
        if (ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d) != LTMC_OK) return;
        std::vector<float> xyz(expected[0].size());
        size_t f = 0;
        bool ok = true;
        int status;
        while ((status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK) ok = ok && f < expected.size() && xyz == expected[f++];
        ltmc_decoder_close(d);
        if (!ok || status != LTMC_END || f != expected.size()) return;
      }
      same[t] = 1;
    });
  for (auto& thread : threads) thread.join();
  REQUIRE(same == std::vector<int>(4, 1));
}

TEST_CASE("C API: the version macros and ltmc_version agree", "[c-api]") {
  REQUIRE(LTMC_API_VERSION == 3);
  REQUIRE(ltmc_version() == (uint32_t(LTMC_VERSION_MAJOR) << 16 | uint32_t(LTMC_VERSION_MINOR) << 8 |
                             uint32_t(LTMC_VERSION_PATCH)));
}

TEST_CASE("C API: a buffer too small is refused, nothing is written, and the decoder goes on", "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop3-k8-conk-v1.2.ltmc");
  const auto expected = frames_of(bytes);

  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  const size_t frame_floats = size_t(info.vertex_count) * 3, face_indices = size_t(info.face_count) * 3;
  // One element more than the call may write, as a guard that must stay untouched.
  std::vector<float> xyz(frame_floats + 1, -7.0f);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), frame_floats - 1) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("next_frame") != std::string::npos);
  REQUIRE(xyz == std::vector<float>(frame_floats + 1, -7.0f));
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), 0) == LTMC_ERROR_INVALID_ARGUMENT);
  for (size_t f = 0; f < expected.size(); ++f) {
    REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), frame_floats - 1) == LTMC_ERROR_INVALID_ARGUMENT);
    REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), frame_floats) == LTMC_OK);
    REQUIRE(std::vector<float>(xyz.begin(), xyz.end() - 1) == expected[f]);  // the same frame, in order
    REQUIRE(xyz.back() == -7.0f);
  }
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), frame_floats) == LTMC_END);

  std::vector<uint32_t> faces(face_indices + 1, 0xdeadbeefu);
  REQUIRE(ltmc_decoder_get_faces(d, faces.data(), face_indices - 1) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(faces == std::vector<uint32_t>(face_indices + 1, 0xdeadbeefu));
  REQUIRE(ltmc_decoder_get_faces(d, faces.data(), face_indices) == LTMC_OK);
  REQUIRE(faces.back() == 0xdeadbeefu);
  ltmc_decoder_close(d);

  // Push mode: the check waits for the header, then refuses in the same way.
  REQUIRE(ltmc_decoder_open_push(nullptr, &d) == LTMC_OK);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), 1) == LTMC_NEED_DATA);
  REQUIRE(ltmc_decoder_push(d, bytes.data(), bytes.size()) == LTMC_OK);
  REQUIRE(ltmc_decoder_push_end(d) == LTMC_OK);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), 1) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), frame_floats) == LTMC_OK);
  REQUIRE(std::vector<float>(xyz.begin(), xyz.end() - 1) == expected[0]);
  ltmc_decoder_close(d);
}

TEST_CASE("C API: settings are checked: 0 is the default, reserved bytes and limits out of range are refused",
          "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop2-k8.ltmc");
  ltmc_settings zero;
  std::memset(&zero, 0, sizeof zero);
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &zero, &d) == LTMC_OK);
  REQUIRE(decode_all(d).size() == 5);
  ltmc_decoder_close(d);

  ltmc_settings settings;
  ltmc_default_settings(&settings);
  settings.reserved[sizeof settings.reserved - 1] = 1;
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("reserved") != std::string::npos);
  ltmc_decoder_close(d);
  REQUIRE(ltmc_decoder_open_push(&settings, &d) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_decoder_push(d, bytes.data(), bytes.size()) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_decoder_push_end(d) == LTMC_ERROR_INVALID_ARGUMENT);
  ltmc_decoder_close(d);

  ltmc_default_settings(&settings);
  settings.max_vertices = LTMC_MAX_VERTICES_LIMIT + 1;
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("max_vertices") != std::string::npos);
  ltmc_decoder_close(d);
  ltmc_default_settings(&settings);
  settings.max_faces = LTMC_MAX_FACES_LIMIT + 1;
  REQUIRE(ltmc_decoder_open_file_with("unused.ltmc", &settings, &d) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("max_faces") != std::string::npos);
  ltmc_decoder_close(d);

  ltmc_default_settings(&settings);
  settings.max_vertices = 100;  // a limit that is in range but lower than the file needs
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_ERROR_LIMIT);
  ltmc_decoder_close(d);
}

TEST_CASE("C API: get_info says which face order get_faces gives", "[c-api]") {
  ltmc::app::MeshSequence original = ltmc::app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  for (const char* name : {"pcow-5frames-gop3-k8-modes-v1.2.ltmc", "pcow-5frames-gop3-k8-conk-v1.2.ltmc"}) {
    std::vector<uint8_t> bytes = vector_file(name);
    ltmc_decoder* d = nullptr;
    REQUIRE(ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d) == LTMC_OK);
    ltmc_info info;
    REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
    std::vector<uint32_t> faces(size_t(info.face_count) * 3);
    REQUIRE(ltmc_decoder_get_faces(d, faces.data(), faces.size()) == LTMC_OK);
    REQUIRE(ltmc::same_triangles(faces, original.faces));
    if (std::string(name).find("conk") != std::string::npos) {
      REQUIRE(info.face_order == LTMC_FACE_ORDER_KEY_FRAME);
      REQUIRE(faces != original.faces);  // the key frame's order is not the input's here
    } else {
      REQUIRE(info.face_order == LTMC_FACE_ORDER_INPUT);
      REQUIRE(faces == original.faces);
    }
    ltmc_decoder_close(d);
  }
}

TEST_CASE("C API: error kinds come from the parser, not from the message's words", "[c-api]") {
  std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop3-k8-rmod-v1.3.ltmc");
  // A zero vertex count breaks the format (MALFORMED); a count over the decoder's limit breaks only
  // its settings (LIMIT), though both messages are about the same field.
  std::vector<uint8_t> zero_vertices = ltmc::test::rewrite_chunks(bytes, [](size_t, ltmc::format::Chunk& chunk) {
    if (chunk.type == ltmc::format::kSequenceHeaderChunk) std::fill(chunk.payload.begin(), chunk.payload.begin() + 4, 0);
    return true;
  });
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory(zero_vertices.data(), zero_vertices.size(), &d) == LTMC_ERROR_MALFORMED);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("vertex count is zero") != std::string::npos);
  ltmc_decoder_close(d);
  ltmc_settings settings;
  ltmc_default_settings(&settings);
  settings.max_vertices = 1000;
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_ERROR_LIMIT);
  ltmc_decoder_close(d);
  // The residual modes' memory (R17), checked when their RMOD is read: over a limit that the
  // sequence header alone fits.
  ltmc::format::SequenceHeader header;
  ltmc::test::rewrite_chunks(bytes, [&](size_t, ltmc::format::Chunk& chunk) {
    std::string message;
    if (chunk.type == ltmc::format::kSequenceHeaderChunk)
      REQUIRE(ltmc::format::parse(chunk.payload, ltmc::format::DecodeLimits{}, header, message));
    return true;
  });
  ltmc_default_settings(&settings);
  settings.max_memory_bytes =
      ltmc::format::estimated_decoder_memory(header.vertex_count, header.face_count, header.max_clusters);
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  std::vector<float> xyz(size_t(info.vertex_count) * 3);
  int status;
  while ((status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK) {
  }
  INFO(ltmc_decoder_error_message(d));
  REQUIRE(status == LTMC_ERROR_LIMIT);
  REQUIRE(std::string(ltmc_decoder_error_message(d)).find("residual modes would need") != std::string::npos);
  ltmc_decoder_close(d);
}

TEST_CASE("C API: vertex_normals weighs each triangle by its area, and refuses an index out of range", "[c-api]") {
  // A flat square (two triangles, counter-clockwise seen from +z), a roof of two slopes of unequal
  // areas over the edge 4-5, and vertex 8 in no triangle.
  const std::vector<float> xyz = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,  // the square
                                  0, 0, 5, 1, 0, 5, 0, 2, 6, 1, -1, 4,  // the roof: 4-5 its ridge
                                  7, 7, 7};
  const std::vector<uint32_t> faces = {0, 1, 2, 0, 2, 3, 4, 5, 6, 5, 4, 7};
  std::vector<float> normals(xyz.size(), 9.0f);
  REQUIRE(ltmc_vertex_normals(xyz.data(), 9, faces.data(), 4, normals.data()) == LTMC_OK);
  // Expected, formed here another way: each face's (b - a) × (c - a), summed per vertex.
  std::vector<double> sums(xyz.size(), 0.0);
  for (size_t t = 0; t < 4; ++t) {
    const float* a = &xyz[3 * faces[3 * t]];
    const float* b = &xyz[3 * faces[3 * t + 1]];
    const float* c = &xyz[3 * faces[3 * t + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (size_t k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) sums[3 * faces[3 * t + k] + i] += n[i];
  }
  for (size_t v = 0; v < 8; ++v) {
    const double length = std::sqrt(sums[3 * v] * sums[3 * v] + sums[3 * v + 1] * sums[3 * v + 1] + sums[3 * v + 2] * sums[3 * v + 2]);
    for (int i = 0; i < 3; ++i) REQUIRE(normals[3 * v + i] == Approx(sums[3 * v + i] / length).margin(1e-6));
  }
  for (size_t v = 0; v < 4; ++v) REQUIRE(normals[3 * v + 2] == 1.0f);  // the square faces +z
  // The ridge's normal is the sum of its slopes' (0, -1, 2) and (0, -1, 1), twice their areas along
  // their normals: (0, -2, 3) / sqrt(13); the mean of unit normals would give y = -0.585.
  REQUIRE(normals[3 * 4 + 1] == Approx(-2 / std::sqrt(13.0)).margin(1e-6));
  REQUIRE(normals[3 * 4 + 2] == Approx(3 / std::sqrt(13.0)).margin(1e-6));
  for (int i = 0; i < 3; ++i) REQUIRE(normals[3 * 8 + i] == 0.0f);

  std::vector<float> untouched(xyz.size(), 9.0f);
  const std::vector<uint32_t> bad = {0, 1, 9};
  REQUIRE(ltmc_vertex_normals(xyz.data(), 9, bad.data(), 1, untouched.data()) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(untouched == std::vector<float>(xyz.size(), 9.0f));
  REQUIRE(ltmc_vertex_normals(nullptr, 9, faces.data(), 4, untouched.data()) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_vertex_normals(xyz.data(), 9, nullptr, 4, untouched.data()) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_vertex_normals(xyz.data(), 9, faces.data(), 4, nullptr) == LTMC_ERROR_INVALID_ARGUMENT);
}
