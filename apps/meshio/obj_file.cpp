#include "obj_file.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "mesh_file_common.h"
#include "text_scan.h"

namespace ltmc::meshio {
namespace detail {

MeshData parse_obj(const std::string& path, const std::string& data) {
  MeshData mesh;
  const char* p = data.data();
  const char* const end = p + data.size();
  size_t line = 0;
  // Positive indices may point forward, so they are checked against the final vertex count.
  uint64_t max_index = 0;  // largest 1-based positive index seen
  size_t max_index_line = 0;
  std::vector<uint32_t> poly;

  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    const char* q = skip_spaces(p, eol);
    p = eol < end ? eol + 1 : end;
    if (q == eol || (q + 1 < eol && !is_space(q[1]))) continue;  // blank, or keyword longer than 1

    if (*q == 'v') {
      ++q;
      for (size_t k = 0; k < 3; ++k) {
        q = skip_spaces(q, eol);
        if (q == eol || *q == '#') fail_line(path, line, "vertex has fewer than 3 coordinates");
        double v;
        const char* r = parse_real(q, eol, v);
        if (!r || (r < eol && !is_space(*r) && *r != '#'))
          fail_line(path, line, "malformed number " + excerpt({q, size_t(token_end(q, eol) - q)}));
        if (!std::isfinite(v))
          fail_line(path, line, "coordinate " + excerpt({q, size_t(r - q)}) + " is not finite");
        mesh.positions.push_back(v);
        q = r;
      }
    } else if (*q == 'f') {
      ++q;
      poly.clear();
      const uint64_t nverts = mesh.positions.size() / 3;
      for (;;) {
        q = skip_spaces(q, eol);
        if (q == eol || *q == '#') break;
        const char* tok_end = token_end(q, eol);
        int64_t idx;
        const char* r = parse_int(q, eol, idx);
        if (r && r < eol && *r == '/') r = tok_end;  // texture / normal indices are not used
        if (!r || (r < eol && !is_space(*r) && *r != '#'))
          fail_line(path, line, "malformed face corner " + excerpt({q, size_t(tok_end - q)}));
        uint64_t v;
        if (idx == 0) {
          fail_line(path, line, "face index 0 (OBJ indices start at 1)");
        } else if (idx < 0) {
          const uint64_t back = 0 - static_cast<uint64_t>(idx);
          if (back > nverts)
            fail_line(path, line,
                      "relative face index " + std::to_string(idx) + " reaches before the first vertex (" +
                          std::to_string(nverts) + " vertices so far)");
          v = nverts - back;
        } else {
          if (static_cast<uint64_t>(idx) > std::numeric_limits<uint32_t>::max())
            fail_line(path, line, "face index " + std::to_string(idx) + " is too large");
          if (static_cast<uint64_t>(idx) > max_index) {
            max_index = static_cast<uint64_t>(idx);
            max_index_line = line;
          }
          v = static_cast<uint64_t>(idx) - 1;
        }
        poly.push_back(static_cast<uint32_t>(v));
        q = r;
      }
      if (poly.size() < 3)
        fail_line(path, line,
                  "face has " + std::to_string(poly.size()) + " corners, at least 3 are needed");
      add_polygon(mesh.faces, poly);
    }
  }

  const uint64_t nverts = mesh.vertex_count();
  if (nverts == 0) fail(path, "no vertices");
  if (max_index > nverts)
    fail_line(path, max_index_line,
              "face index " + std::to_string(max_index) + " is past the " + std::to_string(nverts) +
                  " vertices");
  return mesh;
}

}  // namespace detail

namespace {

// Like printf %.9g, but independent of the C locale.
void append_g9(std::string& out, float v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, static_cast<double>(v), std::chars_format::general, 9);
  out.append(tmp, r.ptr);
}

void append_uint(std::string& out, uint64_t v) {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  out.append(tmp, r.ptr);
}

}  // namespace

using detail::check_frame;
using detail::Writer;

void write_obj(const std::string& path, const float* xyz, size_t vertex_count,
               const std::vector<uint32_t>& faces) {
  check_frame(path, xyz, vertex_count, faces);
  Writer w(path);
  std::string& out = w.buf();
  for (size_t i = 0; i < vertex_count; ++i) {
    out += 'v';
    for (size_t k = 0; k < 3; ++k) {
      out += ' ';
      append_g9(out, xyz[3 * i + k]);
    }
    out += '\n';
    w.maybe_flush();
  }
  for (size_t i = 0; i < faces.size(); i += 3) {
    out += 'f';
    for (size_t k = 0; k < 3; ++k) {
      out += ' ';
      append_uint(out, uint64_t(faces[i + k]) + 1);
    }
    out += '\n';
    w.maybe_flush();
  }
  w.finish();
}

}  // namespace ltmc::meshio
