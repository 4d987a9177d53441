// Topology changes (format 1.8 segments) through the C API, as a player meets them. The sample in
// four segments (the whole mesh with texture coordinates; half its faces, their vertices
// compacted; the whole mesh less one face; one frame of the whole mesh) is read by players that
// opt in (ltmc_settings.accept_topology_changes) and by players that do not, and checked against
// the C++ decoder's frames, faces and texture coordinates of each frame.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "chunk_edit.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/segment_encoding.h"
#include "format/container.h"
#include "format/seek_index_chunk.h"
#include "ltmc/ltmc.h"

namespace {

// A player built for API version 2 has reserved bytes where accept_topology_changes now is, and
// the same struct sizes.
static_assert(sizeof(ltmc_settings) == 64 && offsetof(ltmc_settings, accept_topology_changes) == 24,
              "ltmc_settings keeps version 2's layout");
static_assert(sizeof(ltmc_info) == 64 && offsetof(ltmc_info, segment) == 36, "ltmc_info keeps version 2's layout");

struct SampleSegment {
  uint32_t first_frame, frame_count;
  std::vector<uint32_t> faces;     // renumbered to the kept vertices
  std::vector<uint32_t> vertices;  // the sample's vertex for each kept one
  bool texture_coordinates;
};

// The four segments, encoded as one file at GOP 3 (key frames 0, 3; 4; 7; 9), each with its faces
// in its first key frame's order (CONK) or in the input's (CONN).
struct SegmentedFile {
  ltmc::app::MeshSequence sequence = ltmc::app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  std::vector<SampleSegment> segments;
  std::vector<uint8_t> bytes;

  explicit SegmentedFile(bool keep_face_order) {
    const std::vector<uint32_t>& all = sequence.faces;
    const size_t face_count = all.size() / 3;
    add(0, 4, all, true);
    add(4, 3, {all.begin(), all.begin() + 3 * (face_count / 2)}, false);
    add(7, 2, {all.begin() + 3, all.end()}, false);
    add(9, 1, all, false);
    encode(keep_face_order);
  }
  uint32_t frame_count() const { return segments.back().first_frame + segments.back().frame_count; }
  const SampleSegment& segment_of(uint32_t frame) const {
    size_t s = segments.size() - 1;
    while (segments[s].first_frame > frame) --s;
    return segments[s];
  }
  uint32_t segment_number(uint32_t frame) const { return uint32_t(&segment_of(frame) - segments.data()); }

 private:
  void add(uint32_t first, uint32_t count, const std::vector<uint32_t>& sample_faces, bool texture_coordinates) {
    SampleSegment s{first, count, {}, {}, texture_coordinates};
    std::vector<uint32_t> kept(sequence.vertex_count, UINT32_MAX);
    for (uint32_t v : sample_faces) {
      if (kept[v] == UINT32_MAX) kept[v] = uint32_t(s.vertices.size()), s.vertices.push_back(v);
      s.faces.push_back(kept[v]);
    }
    segments.push_back(std::move(s));
  }
  void encode(bool keep_face_order) {
    const ltmc::FrameSource whole = ltmc::app::mesh_frame_source(sequence);
    const ltmc::FrameSource source = [&](uint32_t t, std::vector<double>& xyz, std::string& error) {
      std::vector<double> all;
      if (!whole(t, all, error)) return false;
      const SampleSegment& s = segment_of(t);
      xyz.resize(3 * s.vertices.size());
      for (size_t i = 0; i < s.vertices.size(); ++i)
        for (int k = 0; k < 3; ++k) xyz[3 * i + k] = all[3 * s.vertices[i] + k];
      return true;
    };
    std::vector<ltmc::SegmentInput> inputs;
    for (const SampleSegment& s : segments) {
      ltmc::SegmentInput input{s.first_frame, s.frame_count, uint32_t(s.vertices.size()), s.faces, nullptr, 0};
      if (s.texture_coordinates) {  // u v per corner from the rest positions: a seam-free map
        auto uvs = std::make_shared<std::vector<double>>();
        std::vector<double> rest;
        std::string error;
        REQUIRE(source(s.first_frame, rest, error));
        for (uint32_t v : s.faces) uvs->insert(uvs->end(), {rest[3 * v], rest[3 * v + 1]});
        input.texture_coordinates = uvs;
      }
      inputs.push_back(std::move(input));
    }
    ltmc::EncoderOptions options;
    options.gop_length = 3;
    options.clusters = 8;
    options.keep_face_order = keep_face_order;
    ltmc::PartSizes sizes;
    std::string error;
    const bool ok = ltmc::encode_segments(options, inputs, source, bytes, sizes, error);
    INFO(error);
    REQUIRE(ok);
  }
};

// The bytes written to a file of their own, for file decoders; removed when done.
struct TemporaryFile {
  std::string path;
  TemporaryFile(const std::vector<uint8_t>& bytes, const std::string& name)
      : path((std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".ltmc")).string()) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  ~TemporaryFile() { std::filesystem::remove(path); }
};

const SegmentedFile& segmented_file(bool keep_face_order = false) {
  static const SegmentedFile in_key_frame_order(false), in_input_order(true);
  return keep_face_order ? in_input_order : in_key_frame_order;
}

// What the C++ decoder gives with each frame: the frame, and its segment's mesh.
struct MeshFrame {
  std::vector<float> xyz;
  std::vector<uint32_t> faces;
  std::vector<float> uvs;  // u v per table entry; empty without texture coordinates
  std::vector<uint32_t> uv_indices;
  uint32_t segment;
};

std::vector<MeshFrame> decoded_by_the_cpp_decoder(const std::vector<uint8_t>& bytes) {
  ltmc::MemorySource source(bytes.data(), bytes.size());
  ltmc::SequenceDecoder decoder(source);
  std::vector<MeshFrame> frames;
  std::vector<float> xyz;
  while (decoder.next_frame(xyz) == ltmc::SequenceDecoder::Status::kFrame) {
    MeshFrame frame{xyz, decoder.faces(), {}, {}, decoder.segment()};
    if (const ltmc::format::TextureCoordinatesChunk* uvs = decoder.texture_coordinates()) {
      for (uint32_t e = 0; e < uvs->entry_count(); ++e) frame.uvs.insert(frame.uvs.end(), {uvs->u(e), uvs->v(e)});
      frame.uv_indices = uvs->corners;
    }
    frames.push_back(std::move(frame));
  }
  INFO(decoder.error());
  REQUIRE(decoder.error().empty());
  return frames;
}

ltmc_settings opting_in(uint32_t threads = 0) {
  ltmc_settings settings;
  ltmc_default_settings(&settings);
  settings.accept_topology_changes = 1;
  settings.threads = threads;
  return settings;
}

// The mesh in force as the C API gives it (get_info, get_faces, get_uvs, get_uv_indices).
struct CMesh {
  ltmc_info info;
  std::vector<uint32_t> faces;
  std::vector<float> uvs;
  std::vector<uint32_t> uv_indices;
};

CMesh mesh_in_force(ltmc_decoder* d) {
  CMesh mesh;
  REQUIRE(ltmc_decoder_get_info(d, &mesh.info) == LTMC_OK);
  mesh.faces.resize(size_t(mesh.info.face_count) * 3);
  REQUIRE(ltmc_decoder_get_faces(d, mesh.faces.data(), mesh.faces.size()) == LTMC_OK);
  if (mesh.info.uv_count > 0) {
    mesh.uvs.resize(size_t(mesh.info.uv_count) * 2);
    mesh.uv_indices.resize(mesh.faces.size());
    REQUIRE(ltmc_decoder_get_uvs(d, mesh.uvs.data(), mesh.uvs.size()) == LTMC_OK);
    REQUIRE(ltmc_decoder_get_uv_indices(d, mesh.uv_indices.data(), mesh.uv_indices.size()) == LTMC_OK);
  } else {
    float uv;
    REQUIRE(ltmc_decoder_get_uvs(d, &uv, 1) == LTMC_ERROR_STATE);
  }
  return mesh;
}

void require_mesh_of(const CMesh& mesh, const MeshFrame& frame) {
  CHECK(mesh.info.segment == frame.segment);
  CHECK(size_t(mesh.info.vertex_count) * 3 == frame.xyz.size());
  CHECK(mesh.faces == frame.faces);
  CHECK(mesh.uvs == frame.uvs);
  CHECK(mesh.uv_indices == frame.uv_indices);
}

// A player's loop: the statuses next_frame returned, in order, and the frames, each checked
// against the C++ decoder's with the mesh the player was last told of.
struct Played {
  std::vector<int> statuses;
  uint32_t frames = 0;
};

Played play_to_the_end(ltmc_decoder* d, const std::vector<MeshFrame>& expected, uint32_t first_frame = 0) {
  Played played;
  CMesh mesh = mesh_in_force(d);
  std::vector<float> xyz(size_t(mesh.info.vertex_count) * 3);
  int status;
  while ((status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK || status == LTMC_NEW_TOPOLOGY) {
    played.statuses.push_back(status);
    if (status == LTMC_NEW_TOPOLOGY) {
      mesh = mesh_in_force(d);
      xyz.assign(size_t(mesh.info.vertex_count) * 3, 0.0f);
      continue;
    }
    const MeshFrame& frame = expected.at(first_frame + played.frames++);
    REQUIRE(xyz == frame.xyz);
    require_mesh_of(mesh, frame);
  }
  INFO(ltmc_decoder_error_message(d));
  REQUIRE(status == LTMC_END);
  return played;
}

// The statuses of a whole file read from frame 0 on: a frame each, LTMC_NEW_TOPOLOGY before each
// segment's first frame but the first segment's.
std::vector<int> statuses_of_a_sequential_read(const SegmentedFile& file) {
  std::vector<int> statuses;
  for (uint32_t t = 0; t < file.frame_count(); ++t) {
    if (t > 0 && file.segment_number(t) != file.segment_number(t - 1)) statuses.push_back(LTMC_NEW_TOPOLOGY);
    statuses.push_back(LTMC_OK);
  }
  return statuses;
}

}  // namespace

TEST_CASE("C API segments: an opted-in player is told of each new topology before its first frame",
          "[c-api][segments]") {
  const bool keep_face_order = GENERATE(false, true);
  INFO((keep_face_order ? "CONN" : "CONK"));
  const SegmentedFile& file = segmented_file(keep_face_order);
  const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(file.bytes);
  REQUIRE(expected.size() == 10);
  const TemporaryFile on_disk(file.bytes, "ltmc-c-api-segments");
  const std::string& path = on_disk.path;
  for (const char* input : {"memory", "file"})
    for (uint32_t threads : {0u, 2u}) {
      INFO(input << ", threads " << threads);
      const ltmc_settings settings = opting_in(threads);
      ltmc_decoder* d = nullptr;
      REQUIRE((std::string(input) == "memory"
                   ? ltmc_decoder_open_memory_with(file.bytes.data(), file.bytes.size(), &settings, &d)
                   : ltmc_decoder_open_file_with(path.c_str(), &settings, &d)) == LTMC_OK);
      ltmc_info info;
      REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
      CHECK(info.segmented == 1);
      CHECK(info.segment_count == 4);
      CHECK(info.segment == 0);
      CHECK(info.frame_count == 10);
      CHECK(info.uv_count > 0);  // the first segment's
      CHECK(info.face_order == (keep_face_order ? LTMC_FACE_ORDER_INPUT : LTMC_FACE_ORDER_KEY_FRAME));
      const Played played = play_to_the_end(d, expected);
      CHECK(played.frames == 10);
      CHECK(played.statuses == statuses_of_a_sequential_read(file));
      ltmc_decoder_close(d);
    }
}

TEST_CASE("C API segments: get_segment lists each segment's first frame, frames and counts", "[c-api][segments]") {
  const SegmentedFile& file = segmented_file();
  const ltmc_settings settings = opting_in();
  const std::vector<uint8_t> unindexed = ltmc::test::rewrite_chunks(
      file.bytes, [](size_t, ltmc::format::Chunk& chunk) { return chunk.type != ltmc::format::kSeekIndexChunk; });
  for (const std::vector<uint8_t>* bytes : {&file.bytes, &unindexed}) {
    INFO((bytes == &file.bytes ? "from the seek index" : "from a walk over the chunks"));
    ltmc_decoder* d = nullptr;
    REQUIRE(ltmc_decoder_open_memory_with(bytes->data(), bytes->size(), &settings, &d) == LTMC_OK);
    for (uint32_t s = 0; s < file.segments.size(); ++s) {
      ltmc_segment segment;
      std::memset(&segment, 0xAB, sizeof segment);
      REQUIRE(ltmc_decoder_get_segment(d, s, &segment) == LTMC_OK);
      CHECK(segment.first_frame == file.segments[s].first_frame);
      CHECK(segment.frame_count == file.segments[s].frame_count);
      CHECK(segment.vertex_count == file.segments[s].vertices.size());
      CHECK(segment.face_count == file.segments[s].faces.size() / 3);
      for (uint8_t byte : segment.reserved) CHECK(byte == 0);
    }
    ltmc_segment untouched;
    std::memset(&untouched, 0xAB, sizeof untouched);
    REQUIRE(ltmc_decoder_get_segment(d, 4, &untouched) == LTMC_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(ltmc_decoder_error_message(d)).find("segment 4") != std::string::npos);
    CHECK(untouched.first_frame == 0xABABABABu);
    // Listing moved nothing: the frames still come from frame 0.
    CHECK(play_to_the_end(d, decoded_by_the_cpp_decoder(file.bytes)).frames == 10);
    ltmc_decoder_close(d);
  }
}

TEST_CASE("C API segments: after LTMC_NEW_TOPOLOGY the buffers are checked against the new counts",
          "[c-api][segments]") {
  const SegmentedFile& file = segmented_file();
  const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(file.bytes);
  const ltmc_settings settings = opting_in();
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory_with(file.bytes.data(), file.bytes.size(), &settings, &d) == LTMC_OK);
  const size_t whole = 3 * size_t(file.sequence.vertex_count);
  const size_t half = 3 * file.segments[1].vertices.size();
  std::vector<float> xyz(whole + 1, -7.0f);
  for (uint32_t t = 0; t < 4; ++t) REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), whole) == LTMC_OK);
  // Into the smaller mesh: announced, nothing written, then its frame in a buffer of its size.
  std::fill(xyz.begin(), xyz.end(), -7.0f);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), whole) == LTMC_NEW_TOPOLOGY);
  CHECK(xyz == std::vector<float>(whole + 1, -7.0f));
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  CHECK(3 * size_t(info.vertex_count) == half);
  CHECK(info.uv_count == 0);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), half - 1) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), half) == LTMC_OK);
  CHECK(std::vector<float>(xyz.begin(), xyz.begin() + half) == expected[4].xyz);
  CHECK(xyz[half] == -7.0f);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), half) == LTMC_OK);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), half) == LTMC_OK);
  // Into the larger one: the old buffer is refused for its frame, which then comes whole.
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), half) == LTMC_NEW_TOPOLOGY);
  std::vector<uint32_t> faces(3 * size_t(file.segments[1].faces.size() / 3));
  REQUIRE(ltmc_decoder_get_faces(d, faces.data(), faces.size()) == LTMC_ERROR_INVALID_ARGUMENT);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), half) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(ltmc_decoder_error_message(d)).find("next_frame") != std::string::npos);
  REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), whole) == LTMC_OK);
  CHECK(std::vector<float>(xyz.begin(), xyz.begin() + whole) == expected[7].xyz);
  ltmc_decoder_close(d);
}

TEST_CASE(
    "C API segments: a seek is followed by LTMC_NEW_TOPOLOGY exactly when it lands in another segment "
    "than the one last announced",
    "[c-api][segments][seek]") {
  const bool keep_face_order = GENERATE(false, true);
  INFO((keep_face_order ? "CONN" : "CONK"));
  const SegmentedFile& file = segmented_file(keep_face_order);
  const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(file.bytes);
  const std::vector<uint8_t> unindexed = ltmc::test::rewrite_chunks(
      file.bytes, [](size_t, ltmc::format::Chunk& chunk) { return chunk.type != ltmc::format::kSeekIndexChunk; });
  for (const std::vector<uint8_t>* bytes : {&file.bytes, &unindexed})
    for (uint32_t threads : {0u, 2u}) {
      const ltmc_settings settings = opting_in(threads);
      ltmc_decoder* d = nullptr;
      REQUIRE(ltmc_decoder_open_memory_with(bytes->data(), bytes->size(), &settings, &d) == LTMC_OK);
      uint32_t announced = 0;
      std::vector<float> xyz(3 * size_t(file.sequence.vertex_count));
      for (uint32_t frame : {8u, 0u, 9u, 5u, 4u, 3u, 7u, 1u, 6u, 9u, 2u, 0u}) {
        INFO("seek to " << frame << (bytes == &file.bytes ? "" : ", no seek index") << ", threads " << threads);
        REQUIRE(ltmc_decoder_seek(d, frame) == LTMC_OK);
        // The mesh in force is the frame's segment's from the seek on.
        require_mesh_of(mesh_in_force(d), expected[frame]);
        const int status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size());
        if (expected[frame].segment != announced) {
          REQUIRE(status == LTMC_NEW_TOPOLOGY);
          announced = expected[frame].segment;
          REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_OK);
        } else {
          REQUIRE(status == LTMC_OK);
        }
        CHECK(std::vector<float>(xyz.begin(), xyz.begin() + expected[frame].xyz.size()) == expected[frame].xyz);
        // Playing on from there meets the next segment as a sequential read does.
        if (frame + 1 < file.frame_count()) {
          const int next = ltmc_decoder_next_frame(d, xyz.data(), xyz.size());
          const bool crosses = expected[frame + 1].segment != announced;
          REQUIRE(next == (crosses ? LTMC_NEW_TOPOLOGY : LTMC_OK));
          if (crosses) {
            announced = expected[frame + 1].segment;
            require_mesh_of(mesh_in_force(d), expected[frame + 1]);
            // A seek while the announced segment's first frame is held: it is dropped, and the
            // rule holds from the new position.
            if (frame == 3 || frame == 6) continue;
            REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_OK);
          }
          CHECK(std::vector<float>(xyz.begin(), xyz.begin() + expected[frame + 1].xyz.size()) ==
                expected[frame + 1].xyz);
        }
      }
      ltmc_decoder_close(d);
    }
}

TEST_CASE("C API segments: push mode tells an opted-in player the same, whatever the pieces", "[c-api][segments]") {
  const bool keep_face_order = GENERATE(false, true);
  INFO((keep_face_order ? "CONN" : "CONK"));
  const SegmentedFile& file = segmented_file(keep_face_order);
  const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(file.bytes);
  for (size_t piece : {size_t(97), size_t(4096), file.bytes.size()}) {
    INFO("pieces of " << piece << " bytes");
    const ltmc_settings settings = opting_in();
    ltmc_decoder* d = nullptr;
    REQUIRE(ltmc_decoder_open_push(&settings, &d) == LTMC_OK);
    size_t offset = 0;
    auto push_more = [&] {
      const size_t n = std::min(piece, file.bytes.size() - offset);
      REQUIRE(ltmc_decoder_push(d, file.bytes.data() + offset, n) == LTMC_OK);
      offset += n;
      if (offset == file.bytes.size()) REQUIRE(ltmc_decoder_push_end(d) == LTMC_OK);
    };
    std::vector<float> xyz(3 * size_t(file.sequence.vertex_count));
    std::vector<int> statuses;
    uint32_t frames = 0, announced = 0;
    int status;
    while ((status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) != LTMC_END) {
      if (status == LTMC_NEED_DATA) {
        // Between meshes, the mesh in force is the announced one's or not yet known, never the next.
        ltmc_info info;
        const int info_status = ltmc_decoder_get_info(d, &info);
        REQUIRE((info_status == LTMC_NEED_DATA || (info_status == LTMC_OK && info.segment == announced)));
        push_more();
        continue;
      }
      INFO(ltmc_decoder_error_message(d));
      REQUIRE((status == LTMC_OK || status == LTMC_NEW_TOPOLOGY));
      statuses.push_back(status);
      if (status == LTMC_NEW_TOPOLOGY) {
        ++announced;
        require_mesh_of(mesh_in_force(d), expected[frames]);
        continue;
      }
      REQUIRE(std::vector<float>(xyz.begin(), xyz.begin() + expected[frames].xyz.size()) == expected[frames].xyz);
      ++frames;
    }
    CHECK(frames == 10);
    CHECK(statuses == statuses_of_a_sequential_read(file));
    ltmc_info info;
    REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
    CHECK(info.segmented == 1);
    CHECK(info.segment_count == 0);  // not known before the frames arrive
    ltmc_segment segment;
    CHECK(ltmc_decoder_get_segment(d, 0, &segment) == LTMC_ERROR_INVALID_ARGUMENT);
    ltmc_decoder_close(d);
  }
}

TEST_CASE("C API segments: a player that does not opt in is refused at open, naming the frame", "[c-api][segments]") {
  const SegmentedFile& file = segmented_file();
  const TemporaryFile on_disk(file.bytes, "ltmc-c-api-segments-refused");
  const std::string& path = on_disk.path;
  const std::vector<uint8_t> unindexed = ltmc::test::rewrite_chunks(
      file.bytes, [](size_t, ltmc::format::Chunk& chunk) { return chunk.type != ltmc::format::kSeekIndexChunk; });
  ltmc_settings version_2_player;  // a player built for API version 2: zero where the setting is
  std::memset(&version_2_player, 0, sizeof version_2_player);
  ltmc_settings defaults;
  ltmc_default_settings(&defaults);
  auto require_refused = [](auto open) {
    ltmc_decoder* d = nullptr;
    REQUIRE(open(&d) == LTMC_ERROR_TOPOLOGY_CHANGES);
    REQUIRE(d != nullptr);
    const std::string message = ltmc_decoder_error_message(d);
    CHECK(message.find("the file's topology changes at frame 4") != std::string::npos);
    CHECK(message.find("accept_topology_changes") != std::string::npos);
    ltmc_info info;
    CHECK(ltmc_decoder_get_info(d, &info) == LTMC_ERROR_TOPOLOGY_CHANGES);
    float xyz[3];
    CHECK(ltmc_decoder_next_frame(d, xyz, 3) == LTMC_ERROR_TOPOLOGY_CHANGES);
    ltmc_decoder_close(d);
  };
  const std::vector<uint8_t>& bytes = file.bytes;
  require_refused([&](ltmc_decoder** d) { return ltmc_decoder_open_memory(bytes.data(), bytes.size(), d); });
  require_refused([&](ltmc_decoder** d) { return ltmc_decoder_open_memory(unindexed.data(), unindexed.size(), d); });
  require_refused([&](ltmc_decoder** d) {
    return ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &version_2_player, d);
  });
  require_refused([&](ltmc_decoder** d) { return ltmc_decoder_open_file(path.c_str(), d); });
  require_refused([&](ltmc_decoder** d) { return ltmc_decoder_open_file_with(path.c_str(), &defaults, d); });
  CHECK(std::string(ltmc_status_string(LTMC_ERROR_TOPOLOGY_CHANGES)) != "unknown status");
  CHECK(std::string(ltmc_status_string(LTMC_NEW_TOPOLOGY)) != "unknown status");
}

TEST_CASE(
    "C API segments: in push mode a player that does not opt in gets the frames before the change, "
    "then the error naming its frame",
    "[c-api][segments]") {
  const SegmentedFile& file = segmented_file();
  const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(file.bytes);
  for (size_t piece : {size_t(97), file.bytes.size()}) {
    INFO("pieces of " << piece << " bytes");
    ltmc_decoder* d = nullptr;
    REQUIRE(ltmc_decoder_open_push(nullptr, &d) == LTMC_OK);
    size_t offset = 0;
    std::vector<float> xyz(3 * size_t(file.sequence.vertex_count) + 1, -7.0f);
    uint32_t frames = 0;
    int status;
    while (true) {
      std::fill(xyz.begin(), xyz.end(), -7.0f);
      status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size());
      if (status == LTMC_OK) {
        REQUIRE(std::vector<float>(xyz.begin(), xyz.end() - 1) == expected[frames++].xyz);
      } else if (status == LTMC_NEED_DATA) {
        const size_t n = std::min(piece, file.bytes.size() - offset);
        REQUIRE(ltmc_decoder_push(d, file.bytes.data() + offset, n) == LTMC_OK);
        offset += n;
        if (offset == file.bytes.size()) REQUIRE(ltmc_decoder_push_end(d) == LTMC_OK);
      } else {
        break;
      }
    }
    REQUIRE(status == LTMC_ERROR_TOPOLOGY_CHANGES);
    CHECK(frames == 4);
    CHECK(xyz == std::vector<float>(xyz.size(), -7.0f));  // nothing of frame 4 written
    CHECK(std::string(ltmc_decoder_error_message(d)).find("the file's topology changes at frame 4") !=
          std::string::npos);
    CHECK(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_ERROR_TOPOLOGY_CHANGES);
    ltmc_decoder_close(d);
  }
}

TEST_CASE("C API segments: a file of one topology reads as before, opted in or not, as one segment",
          "[c-api][segments]") {
  for (const char* name :
       {"pcow-5frames-gop2-k8.ltmc", "pcow-5frames-gop3-k8-uv-seam-v1.5.ltmc", "pcow-5frames-live-gop3-k8-v1.4.ltmc"}) {
    INFO(name);
    const std::vector<uint8_t> bytes = ltmc::app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/" + name);
    const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(bytes);
    for (uint32_t accept : {0u, 1u}) {
      ltmc_settings settings;
      ltmc_default_settings(&settings);
      settings.accept_topology_changes = accept;
      ltmc_decoder* d = nullptr;
      REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_OK);
      ltmc_info info;
      REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
      CHECK(info.segmented == 0);
      CHECK(info.segment_count == 1);
      CHECK(info.segment == 0);
      for (uint8_t byte : info.reserved) CHECK(byte == 0);
      ltmc_segment segment;
      REQUIRE(ltmc_decoder_get_segment(d, 0, &segment) == LTMC_OK);
      CHECK(segment.first_frame == 0);
      CHECK(segment.frame_count == expected.size());
      CHECK(segment.vertex_count == info.vertex_count);
      CHECK(segment.face_count == info.face_count);
      const Played played = play_to_the_end(d, expected);
      CHECK(played.statuses == std::vector<int>(expected.size(), LTMC_OK));
      REQUIRE(ltmc_decoder_seek(d, uint32_t(expected.size() - 1)) == LTMC_OK);
      std::vector<float> xyz(expected.back().xyz.size());
      CHECK(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_OK);
      CHECK(xyz == expected.back().xyz);
      ltmc_decoder_close(d);
    }
  }
  // In push mode a file of one topology is known as one segment once its header is in.
  const std::vector<uint8_t> bytes =
      ltmc::app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/pcow-5frames-gop2-k8.ltmc");
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_push(nullptr, &d) == LTMC_OK);
  ltmc_segment segment;
  CHECK(ltmc_decoder_get_segment(d, 0, &segment) == LTMC_NEED_DATA);
  REQUIRE(ltmc_decoder_push(d, bytes.data(), bytes.size()) == LTMC_OK);
  REQUIRE(ltmc_decoder_get_segment(d, 0, &segment) == LTMC_OK);
  CHECK(segment.frame_count == 5);
  ltmc_decoder_close(d);
}

TEST_CASE("C API segments: accept_topology_changes other than 0 or 1 is refused", "[c-api][segments]") {
  const std::vector<uint8_t> bytes =
      ltmc::app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/pcow-5frames-gop2-k8.ltmc");
  ltmc_settings settings;
  ltmc_default_settings(&settings);
  CHECK(settings.accept_topology_changes == 0);
  settings.accept_topology_changes = 2;
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(ltmc_decoder_error_message(d)).find("accept_topology_changes") != std::string::npos);
  ltmc_decoder_close(d);
  REQUIRE(ltmc_decoder_open_push(&settings, &d) == LTMC_ERROR_INVALID_ARGUMENT);
  ltmc_decoder_close(d);
}

TEST_CASE("C API segments: a file whose sequence header allows segments but that has one reads as one segment",
          "[c-api][segments]") {
  // The vector with SEQH's flag bit 0 set and a seek index with an empty segment list.
  const std::vector<uint8_t> plain =
      ltmc::app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/pcow-5frames-gop2-k8.ltmc");
  const std::vector<uint8_t> bytes = ltmc::test::rewrite_chunks(plain, [](size_t, ltmc::format::Chunk& chunk) {
    if (chunk.type == ltmc::format::kSequenceHeaderChunk) chunk.payload[26] |= 1;
    if (chunk.type == ltmc::format::kSeekIndexChunk) {
      std::vector<ltmc::format::SeekEntry> entries;
      std::string error;
      REQUIRE(ltmc::format::parse_seek_index(chunk.payload, 5, entries, error));
      const std::vector<ltmc::format::SeekSegment> none;
      chunk.payload = ltmc::format::serialize_seek_index(entries, &none);
    }
    return true;
  });
  const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(plain);
  REQUIRE(decoded_by_the_cpp_decoder(bytes).size() == 5);
  {
    // The C++ decoder's look for a change reads the seek index at the file's end, and puts its
    // reader back: the frames still come from frame 0 (ltmc-dec --stream looks first).
    ltmc::MemorySource source(bytes.data(), bytes.size());
    ltmc::SequenceDecoder decoder(source);
    uint32_t change = 0;
    REQUIRE_FALSE(decoder.first_topology_change(change));
    std::vector<float> xyz;
    for (const MeshFrame& frame : expected) {
      REQUIRE(decoder.next_frame(xyz) == ltmc::SequenceDecoder::Status::kFrame);
      CHECK(xyz == frame.xyz);
    }
    std::vector<ltmc::SequenceDecoder::Segment> segments;
    REQUIRE(decoder.list_segments(segments));
    REQUIRE(segments.size() == 1);
    CHECK(decoder.next_frame(xyz) == ltmc::SequenceDecoder::Status::kEnd);
  }
  for (uint32_t accept : {0u, 1u}) {
    INFO("accept_topology_changes " << accept);
    ltmc_settings settings;
    ltmc_default_settings(&settings);
    settings.accept_topology_changes = accept;
    ltmc_decoder* d = nullptr;
    REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_OK);
    ltmc_info info;
    REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
    CHECK(info.segmented == 1);
    CHECK(info.segment_count == 1);
    // Looking for a change at open read the seek index; the frames still come from frame 0.
    CHECK(play_to_the_end(d, expected).statuses == std::vector<int>(5, LTMC_OK));
    ltmc_decoder_close(d);
  }
}

TEST_CASE("C API segments: a seek index whose segments are not where it says gives way to a walk over the chunks",
          "[c-api][segments][seek]") {
  const SegmentedFile& file = segmented_file();
  const std::vector<MeshFrame> expected = decoded_by_the_cpp_decoder(file.bytes);
  // Each segment's SEGM said to start 8 bytes on, inside the chunk: still in order (R16), with a
  // sound CRC, but not a SEGM there.
  bool edited = false;
  const std::vector<uint8_t> bytes = ltmc::test::rewrite_chunks(file.bytes, [&](size_t, ltmc::format::Chunk& chunk) {
    if (chunk.type != ltmc::format::kSeekIndexChunk) return true;
    std::vector<ltmc::format::SeekEntry> entries;
    std::vector<ltmc::format::SeekSegment> segments;
    std::string error;
    REQUIRE(ltmc::format::parse_seek_index(chunk.payload, file.frame_count(), entries, error, &segments));
    REQUIRE(segments.size() == 3);
    for (ltmc::format::SeekSegment& segment : segments) segment.offset += 8;
    chunk.payload = ltmc::format::serialize_seek_index(entries, &segments);
    edited = true;
    return true;
  });
  REQUIRE(edited);
  const ltmc_settings settings = opting_in();
  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  REQUIRE(info.segment_count == 4);
  for (uint32_t s = 0; s < 4; ++s) {
    ltmc_segment segment;
    REQUIRE(ltmc_decoder_get_segment(d, s, &segment) == LTMC_OK);
    CHECK(segment.first_frame == file.segments[s].first_frame);
    CHECK(segment.vertex_count == file.segments[s].vertices.size());
  }
  std::vector<float> xyz(3 * size_t(file.sequence.vertex_count));
  for (uint32_t frame : {8u, 5u, 0u, 9u, 4u}) {
    INFO("seek to " << frame);
    REQUIRE(ltmc_decoder_seek(d, frame) == LTMC_OK);
    int status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size());
    if (status == LTMC_NEW_TOPOLOGY) status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size());
    INFO(ltmc_decoder_error_message(d));
    REQUIRE(status == LTMC_OK);
    CHECK(std::vector<float>(xyz.begin(), xyz.begin() + expected[frame].xyz.size()) == expected[frame].xyz);
    require_mesh_of(mesh_in_force(d), expected[frame]);
  }
  ltmc_decoder_close(d);
}
