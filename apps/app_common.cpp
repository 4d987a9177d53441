#include "app_common.h"

#include <unistd.h>

#include <filesystem>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include "frame_list.h"
#include "mesh_file.h"
#include "point_cache.h"

namespace fs = std::filesystem;

namespace ltmc::app {

MeshSequence open_mesh_sequence(const std::string& input, const std::string& rest_mesh) {
  MeshSequence sequence;
  if (meshio::is_point_cache_path(input)) {
    if (rest_mesh.empty()) throw std::runtime_error(input + ": a point cache has no faces; give them with --rest MESH.obj");
    sequence.cache = std::make_shared<meshio::PointCacheReader>(input);
    meshio::MeshData rest = meshio::read_mesh(rest_mesh);
    if (rest.face_count() == 0) throw std::runtime_error(rest_mesh + ": the mesh has no faces");
    if (rest.vertex_count() != sequence.cache->info().vertex_count)
      throw std::runtime_error(input + ": " + std::to_string(sequence.cache->info().vertex_count) +
                               " vertices where the rest mesh " + rest_mesh + " has " +
                               std::to_string(rest.vertex_count()));
    sequence.files = {input};
    sequence.faces = std::move(rest.faces);
    sequence.corner_uvs = std::move(rest.corner_uvs);
    sequence.vertex_count = sequence.cache->info().vertex_count;
    sequence.frame_count = sequence.cache->info().frame_count;
    sequence.frames_per_second = sequence.cache->info().frames_per_second;
    return sequence;
  }
  sequence.files = meshio::list_frames(input);
  sequence.frame_count = uint32_t(sequence.files.size());
  meshio::MeshData first = meshio::read_mesh(sequence.files[0]);
  if (first.face_count() == 0) throw std::runtime_error(sequence.files[0] + ": the mesh has no faces");
  sequence.faces = first.faces;
  sequence.corner_uvs = std::move(first.corner_uvs);
  sequence.vertex_count = uint32_t(first.vertex_count());
  return sequence;
}

void find_segments(MeshSequence& sequence, bool uvs, uint32_t first, uint32_t last) {
  sequence.segments.clear();
  auto mesh_at = [&](uint32_t index) {
    MeshSequence::Segment mesh;
    mesh.first_frame = mesh.anchor_frame = index;
    if (index == 0 || sequence.cache) {  // read when the sequence was opened
      mesh.vertex_count = sequence.vertex_count;
      mesh.faces = sequence.faces;
      if (uvs) mesh.corner_uvs = sequence.corner_uvs;
      return mesh;
    }
    meshio::MeshData data;
    try {
      data = meshio::read_mesh(sequence.files.at(index));
    } catch (const std::exception& e) {  // the file is named; the frame too, as a segment may start there
      throw std::runtime_error(std::string(e.what()) + " (frame " + std::to_string(index) + ")");
    }
    if (data.face_count() == 0)
      throw std::runtime_error(sequence.files[index] + " (frame " + std::to_string(index) + "): the mesh has no faces");
    mesh.vertex_count = uint32_t(data.vertex_count());
    mesh.faces = std::move(data.faces);
    if (uvs) mesh.corner_uvs = std::move(data.corner_uvs);
    return mesh;
  };
  // "first" (texture_coordinates_checked off): the segment's first frame's coordinates stand for
  // all its frames'.
  auto same_mesh = [&](const MeshSequence::Segment& a, const MeshSequence::Segment& b) {
    return a.vertex_count == b.vertex_count && a.faces == b.faces &&
           (!sequence.texture_coordinates_checked || a.corner_uvs == b.corner_uvs);
  };
  sequence.segments.push_back(mesh_at(first));
  if (sequence.cache) return;
  // A segment that began before `first`: its anchor frame is the earliest with its mesh.
  if (first > 0 && same_mesh(mesh_at(first - 1), sequence.segments[0]))
    for (uint32_t index = 0; index < first; ++index)
      if (same_mesh(mesh_at(index), sequence.segments[0])) {
        sequence.segments[0].anchor_frame = index;
        break;
      }
  for (uint32_t index = first + 1; index <= last && index < sequence.frame_count; ++index) {
    MeshSequence::Segment mesh = mesh_at(index);
    if (!same_mesh(mesh, sequence.segments.back())) sequence.segments.push_back(std::move(mesh));
  }
}

FrameSource mesh_frame_source(const MeshSequence& sequence) {
  // Frame files are read independently, so threads may read them at once; the point cache is one
  // open file, read one frame at a time.
  auto cache_mutex = std::make_shared<std::mutex>();
  return [&sequence, cache_mutex](uint32_t index, std::vector<double>& positions, std::string& error) {
    if (sequence.cache) {
      std::lock_guard<std::mutex> lock(*cache_mutex);
      try {
        sequence.cache->read_frame(index, positions);
        return true;
      } catch (const std::exception& e) {
        error = std::string(e.what()) + " (frame " + std::to_string(index) + ")";
        return false;
      }
    }
    const std::string& file = sequence.files.at(index);
    // The frame's segment, if the segments were found: its mesh is the one to match.
    size_t s = sequence.segments.size();
    while (s > 0 && sequence.segments[s - 1].first_frame > index) --s;
    const bool in_segment = s > 0;
    const uint32_t vertex_count = in_segment ? sequence.segments[s - 1].vertex_count : sequence.vertex_count;
    const std::vector<uint32_t>& faces = in_segment ? sequence.segments[s - 1].faces : sequence.faces;
    const std::vector<double>& corner_uvs = in_segment ? sequence.segments[s - 1].corner_uvs : sequence.corner_uvs;
    const char* first = in_segment ? "its segment's first frame" : "the first frame";
    try {
      meshio::MeshData mesh = meshio::read_mesh(file);
      if (mesh.vertex_count() != vertex_count) {
        error = file + ": " + std::to_string(mesh.vertex_count()) + " vertices where " + first + " has " +
                std::to_string(vertex_count);
        return false;
      }
      if (mesh.faces != faces) {
        error = file + ": its faces differ from " + first + "'s";
        return false;
      }
      if (sequence.texture_coordinates_checked && !mesh.corner_uvs.empty() && mesh.corner_uvs != corner_uvs) {
        error = file + " (frame " + std::to_string(index) + "): its texture coordinates differ from the first frame's" +
                " (ltmc-enc --uv first takes the first frame's)";
        return false;
      }
      positions = std::move(mesh.positions);
      return true;
    } catch (const std::exception& e) {
      error = e.what();
      return false;
    }
  };
}

FrameRange parse_frame_range(const std::string& text, uint32_t frame_count) {
  const std::string bad = "--frames " + text + ": ";
  size_t colon = text.find(':');
  auto number = [&](const std::string& digits) {
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error(bad + "expected A:B, two frame numbers counted from 0");
    return uint32_t(std::stoul(digits));
  };
  if (colon == std::string::npos) number("");
  FrameRange range{number(text.substr(0, colon)), number(text.substr(colon + 1))};
  if (range.first > range.last) throw std::runtime_error(bad + "the first frame comes after the last");
  if (range.last >= frame_count)
    throw std::runtime_error(bad + "the input has only " + std::to_string(frame_count) + " frames (0.." +
                             std::to_string(frame_count - 1) + ")");
  return range;
}

std::string parse_target(const std::string& text, EncoderTarget& target) {
  const std::string bad = "--target " + text + ": ";
  const size_t equals = text.find('=');
  const std::string name = text.substr(0, equals);
  using Measure = EncoderTarget::Measure;
  const Measure measure = name == "kg"       ? Measure::kKg
                          : name == "normal" ? Measure::kNormal
                          : name == "vertex" ? Measure::kVertex
                          : name == "bpvf"   ? Measure::kBpvf
                                             : Measure::kNone;
  if (equals == std::string::npos || measure == Measure::kNone)
    return bad + "expected kg=P, normal=D, vertex=E or bpvf=B";
  const std::string digits = text.substr(equals + 1);
  char* end = nullptr;
  const double value = digits.empty() ? 0 : std::strtod(digits.c_str(), &end);
  if (digits.empty() || *end != '\0' || !(value > 0) || !std::isfinite(value))
    return bad + "the value must be a positive number";
  target.measure = measure;
  target.value = value;
  return {};
}

std::vector<uint8_t> read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return bytes;
}

PendingOutput::PendingOutput(std::string final_path) : final_(std::move(final_path)) {
  fs::path p(final_);
  // Same folder (so the final rename is atomic) and same extension (writers choose a format by it).
  temporary_ = (p.parent_path() / ("." + p.stem().string() + ".partial-" + std::to_string(getpid()) +
                                   p.extension().string()))
                   .string();
}

PendingOutput::~PendingOutput() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(temporary_, ignored);
  }
}

void PendingOutput::commit(bool replace_existing) {
  std::error_code ec;
  if (fs::exists(final_)) {
    if (!replace_existing) throw std::runtime_error(final_ + ": exists (use -y to overwrite)");
    if (fs::is_directory(final_) && fs::is_directory(temporary_)) fs::remove_all(final_, ec);
  }
  fs::rename(temporary_, final_, ec);
  if (ec) throw std::runtime_error(final_ + ": cannot move the output into place: " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  PendingOutput pending(path);
  {
    std::ofstream out(pending.temporary_path(), std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error(path + ": write error");
  }
  pending.commit(true);
}

}  // namespace ltmc::app
