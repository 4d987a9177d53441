// segment_sequence INPUT OUTPUT --segments 0:1,20:0.5,40:0.25: test data whose topology changes at
// key frames. It takes a sequence with fixed connectivity (a folder of OBJ or PLY frames) and cuts
// it into segments; each segment keeps the mesh simplified by meshoptimizer on the segment's first
// frame, and applies that one index buffer to every frame of the segment. Every frame of a segment
// then has the same vertices (a subset of the input's, in the input's order) and the same faces,
// and a new segment starts a new connectivity. Output: OUTPUT/frame_0000.obj, frame_0001.obj, ...
// with v and f lines (and vt, f v/t when the input has texture coordinates).
//
// Deterministic: the same input and options give the same bytes (meshopt_simplify has no
// randomness, and nothing here depends on hash order or threads).
#include <meshoptimizer.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "frame_list.h"
#include "mesh_file.h"

namespace {

struct Segment {
  size_t first_frame = 0;  // index into the input's frames, in natural order
  double face_fraction = 1;
};

// "0:1,20:0.5,40:0.25" → segments starting at frames 0, 20 and 40. The first must start at frame
// 0 (every frame belongs to a segment), starts must increase, and fractions lie in (0, 1].
std::vector<Segment> parse_segments(const std::string& text) {
  std::vector<Segment> segments;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const size_t colon = item.find(':');
    Segment s;
    size_t used_frame = 0, used_fraction = 0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      s.first_frame = std::stoul(item.substr(0, colon), &used_frame);
      s.face_fraction = std::stod(item.substr(colon + 1), &used_fraction);
    } catch (const std::exception&) {
      throw std::runtime_error("--segments: '" + item + "' is not FRAME:FRACTION");
    }
    if (used_frame != colon || used_fraction != item.size() - colon - 1)
      throw std::runtime_error("--segments: '" + item + "' is not FRAME:FRACTION");
    if (!(s.face_fraction > 0 && s.face_fraction <= 1))
      throw std::runtime_error("--segments: '" + item + "': the fraction must be in (0, 1]");
    if (segments.empty() && s.first_frame != 0)
      throw std::runtime_error("--segments: the first segment must start at frame 0");
    if (!segments.empty() && s.first_frame <= segments.back().first_frame)
      throw std::runtime_error("--segments: segment starts must increase");
    segments.push_back(s);
    at = comma + 1;
  }
  return segments;
}

// One segment's connectivity, as indices into the input frames' vertices and corners.
struct SegmentConnectivity {
  std::vector<uint32_t> vertices;  // the input vertices kept, ascending: output vertex i is input vertices[i]
  std::vector<uint32_t> faces;     // 3 per triangle, indices into `vertices`
  // With texture coordinates: output table entry i takes the (u, v) of input corner uv_corners[i],
  // and face corner c names entry corner_uvs[c]. Both empty without texture coordinates.
  std::vector<uint32_t> uv_corners;
  std::vector<uint32_t> corner_uvs;
  float simplify_error = 0;  // meshopt_simplify's result error, relative to the mesh's extent
};

// Simplifies `first` (the segment's first frame) to about `fraction` of its faces. With texture
// coordinates the simplifier works on wedges, one per distinct (vertex, u, v): two wedges of a
// vertex sit at the same position, which meshopt_simplify treats as a seam and keeps, so every
// simplified corner still names one (vertex, u, v) of the input.
SegmentConnectivity simplify_segment(const ltmc::meshio::MeshData& first, double fraction, float max_error) {
  const bool has_uvs = !first.corner_uvs.empty();
  std::vector<uint32_t> wedge_vertex, wedge_corner, corner_wedge(first.faces.size());
  if (has_uvs) {
    // std::map, not a hash map, so that wedges are numbered by first use whatever the library.
    std::map<std::tuple<uint32_t, double, double>, uint32_t> wedge_of;
    for (size_t c = 0; c < first.faces.size(); ++c) {
      const auto key = std::make_tuple(first.faces[c], first.corner_uvs[2 * c], first.corner_uvs[2 * c + 1]);
      const auto [it, added] = wedge_of.emplace(key, static_cast<uint32_t>(wedge_vertex.size()));
      if (added) {
        wedge_vertex.push_back(first.faces[c]);
        wedge_corner.push_back(static_cast<uint32_t>(c));
      }
      corner_wedge[c] = it->second;
    }
  } else {
    wedge_vertex.resize(first.vertex_count());
    for (size_t v = 0; v < wedge_vertex.size(); ++v) wedge_vertex[v] = static_cast<uint32_t>(v);
    corner_wedge = first.faces;
  }

  std::vector<uint32_t> kept = corner_wedge;
  SegmentConnectivity out;
  if (fraction < 1) {
    std::vector<float> wedge_xyz(3 * wedge_vertex.size());
    for (size_t w = 0; w < wedge_vertex.size(); ++w)
      for (int k = 0; k < 3; ++k) wedge_xyz[3 * w + k] = static_cast<float>(first.positions[3 * wedge_vertex[w] + k]);
    const size_t target = static_cast<size_t>(fraction * first.face_count()) * 3;
    const size_t count =
        meshopt_simplify(kept.data(), corner_wedge.data(), corner_wedge.size(), wedge_xyz.data(), wedge_vertex.size(),
                         3 * sizeof(float), target, max_error, 0, &out.simplify_error);
    kept.resize(count);
  }
  if (kept.empty()) throw std::runtime_error("the simplified mesh has no faces left");

  // Keep the input's order of vertices (and of table entries): a subset of a coherent order is
  // still coherent, and the segments then differ only in what they leave out.
  std::vector<uint32_t> vertex_index(first.vertex_count(), UINT32_MAX), wedge_index(wedge_vertex.size(), UINT32_MAX);
  for (uint32_t w : kept) {
    vertex_index[wedge_vertex[w]] = 0;
    wedge_index[w] = 0;
  }
  for (size_t v = 0; v < vertex_index.size(); ++v)
    if (vertex_index[v] == 0) {
      vertex_index[v] = static_cast<uint32_t>(out.vertices.size());
      out.vertices.push_back(static_cast<uint32_t>(v));
    }
  for (uint32_t w : kept) out.faces.push_back(vertex_index[wedge_vertex[w]]);
  if (has_uvs) {
    for (size_t w = 0; w < wedge_index.size(); ++w)
      if (wedge_index[w] == 0) {
        wedge_index[w] = static_cast<uint32_t>(out.uv_corners.size());
        out.uv_corners.push_back(wedge_corner[w]);
      }
    for (uint32_t w : kept) out.corner_uvs.push_back(wedge_index[w]);
  }
  return out;
}

// Shortest text that reads back as the same double: the input's own digits for a value read from
// text (crane's 6 significant digits stay 6), and the same bytes on every run.
void append_number(std::string& out, double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  out.append(text, result.ptr);
}

// Writes one frame of a segment: `frame` is the input frame, of the segment's first frame's
// vertex count and faces.
void write_segment_frame(const std::string& path, const ltmc::meshio::MeshData& frame,
                         const SegmentConnectivity& segment) {
  std::string text;
  text.reserve(40 * (segment.vertices.size() + segment.faces.size()));
  for (uint32_t v : segment.vertices) {
    text += 'v';
    for (int k = 0; k < 3; ++k) append_number(text += ' ', frame.positions[3 * v + k]);
    text += '\n';
  }
  for (uint32_t c : segment.uv_corners) {
    text += "vt";
    for (int k = 0; k < 2; ++k) append_number(text += ' ', frame.corner_uvs[2 * c + k]);
    text += '\n';
  }
  for (size_t c = 0; c < segment.faces.size(); c += 3) {
    text += 'f';
    for (size_t k = c; k < c + 3; ++k) {
      text += ' ' + std::to_string(segment.faces[k] + 1);
      if (!segment.corner_uvs.empty()) text += '/' + std::to_string(segment.corner_uvs[k] + 1);
    }
    text += '\n';
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  if (std::fclose(file) != 0 || !written) throw std::runtime_error(path + ": write error");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "Test data for topology that changes at key frames: cuts a fixed-connectivity sequence into segments, "
      "each with the mesh simplified (meshoptimizer) on its first frame, the same faces for all its frames."};
  std::string input, output, segments_text = "0:1";
  float max_error = 0.05f;
  size_t frame_limit = 0;
  cli.add_option("INPUT", input, "folder of OBJ or PLY frames (or a printf pattern), one connectivity")->required();
  cli.add_option("OUTPUT", output, "folder to write frame_0000.obj, ... into (created if missing)")->required();
  cli.add_option("--segments", segments_text,
                 "FRAME:FRACTION,...: a segment starts at each 0-based FRAME, keeping FRACTION of the faces "
                 "(1 keeps the mesh as it is); the first starts at 0")
      ->capture_default_str();
  cli.add_option("--max-error", max_error,
                 "meshopt_simplify's target error, relative to the mesh's extent: it stops there even above the "
                 "target face count")
      ->capture_default_str();
  cli.add_option("--frames", frame_limit, "only the first N frames (0: all)")->capture_default_str();
  CLI11_PARSE(cli, argc, argv);

  try {
    const std::vector<Segment> segments = parse_segments(segments_text);
    std::vector<std::string> frames = ltmc::meshio::list_frames(input);
    if (frame_limit != 0 && frame_limit < frames.size()) frames.resize(frame_limit);
    if (segments.back().first_frame >= frames.size())
      throw std::runtime_error("--segments: a segment starts at frame " + std::to_string(segments.back().first_frame) +
                               ", past the " + std::to_string(frames.size()) + " frames");
    std::filesystem::create_directories(output);

    for (size_t s = 0; s < segments.size(); ++s) {
      const size_t begin = segments[s].first_frame;
      const size_t end = s + 1 < segments.size() ? segments[s + 1].first_frame : frames.size();
      const ltmc::meshio::MeshData first = ltmc::meshio::read_mesh(frames[begin]);
      const SegmentConnectivity segment = simplify_segment(first, segments[s].face_fraction, max_error);
      for (size_t f = begin; f < end; ++f) {
        const ltmc::meshio::MeshData frame = f == begin ? first : ltmc::meshio::read_mesh(frames[f]);
        // One index buffer for the whole segment only makes sense if the input's connectivity is fixed.
        if (frame.positions.size() != first.positions.size() || frame.faces != first.faces ||
            frame.corner_uvs.size() != first.corner_uvs.size())
          throw std::runtime_error(frames[f] + ": its vertices, faces or texture coordinates differ from " +
                                   frames[begin] + "'s (the input must have one connectivity)");
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04zu.obj", f);
        write_segment_frame((std::filesystem::path(output) / name).string(), frame, segment);
      }
      std::printf(
          "segment %zu: frames %zu-%zu: %zu vertices, %zu faces (target %zu of %zu), %zu uv entries, error %.4g\n", s,
          begin, end - 1, segment.vertices.size(), segment.faces.size() / 3,
          static_cast<size_t>(segments[s].face_fraction * first.face_count()), first.face_count(),
          segment.uv_corners.size(), segment.simplify_error);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "segment_sequence: %s\n", e.what());
    return 1;
  }
}
