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
  // Texture coordinates: the vt lines, and per face corner (fanned like the faces) the vt it names
  // (0-based), or kNoTexcoord. Positive vt indices may point forward too.
  constexpr uint32_t kNoTexcoord = UINT32_MAX;
  std::vector<double> texcoords;
  std::vector<uint32_t> poly_texcoords, corner_texcoords;
  uint64_t max_texcoord = 0;
  size_t max_texcoord_line = 0, line_with_texcoords = 0, line_without_texcoords = 0;

  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    const char* q = skip_spaces(p, eol);
    p = eol < end ? eol + 1 : end;
    if (q + 2 <= eol && q[0] == 'v' && q[1] == 't' && (q + 2 == eol || is_space(q[2]))) {
      // vt u [v [w]]: v is 0 when left out, w is not used.
      q += 2;
      double uv[2] = {0, 0};
      for (size_t k = 0; k < 2; ++k) {
        q = skip_spaces(q, eol);
        if (q == eol || *q == '#') {
          if (k == 0) fail_line(path, line, "texture coordinate without a value");
          break;
        }
        const char* r = parse_real(q, eol, uv[k]);
        if (!r || (r < eol && !is_space(*r) && *r != '#'))
          fail_line(path, line, "malformed number " + excerpt({q, size_t(token_end(q, eol) - q)}));
        if (!std::isfinite(uv[k]))
          fail_line(path, line, "texture coordinate " + excerpt({q, size_t(r - q)}) + " is not finite");
        q = r;
      }
      texcoords.insert(texcoords.end(), {uv[0], uv[1]});
      continue;
    }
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
      poly_texcoords.clear();
      const uint64_t nverts = mesh.positions.size() / 3;
      for (;;) {
        q = skip_spaces(q, eol);
        if (q == eol || *q == '#') break;
        const char* tok_end = token_end(q, eol);
        int64_t idx;
        const char* r = parse_int(q, eol, idx);
        uint32_t texcoord = kNoTexcoord;
        if (r && r < eol && *r == '/') {
          // a/t, a/t/n or a//n: the texture index t if there is one; normals are not used.
          int64_t t;
          const char* after = r + 1 < tok_end && r[1] != '/' ? parse_int(r + 1, tok_end, t) : nullptr;
          if (after && (after == tok_end || *after == '/')) {
            if (t == 0) fail_line(path, line, "texture coordinate index 0 (OBJ indices start at 1)");
            const uint64_t count = texcoords.size() / 2;
            if (t < 0) {
              const uint64_t back = 0 - static_cast<uint64_t>(t);
              if (back > count)
                fail_line(path, line,
                          "relative texture coordinate index " + std::to_string(t) +
                              " reaches before the first one (" + std::to_string(count) + " so far)");
              texcoord = uint32_t(count - back);
            } else {
              if (static_cast<uint64_t>(t) >= kNoTexcoord)
                fail_line(path, line, "texture coordinate index " + std::to_string(t) + " is too large");
              if (static_cast<uint64_t>(t) > max_texcoord) {
                max_texcoord = static_cast<uint64_t>(t);
                max_texcoord_line = line;
              }
              texcoord = uint32_t(t - 1);
            }
          } else if (r + 1 < tok_end && r[1] != '/') {
            fail_line(path, line, "malformed face corner " + excerpt({q, size_t(tok_end - q)}));
          }
          r = tok_end;
        }
        if (!r || (r < eol && !is_space(*r) && *r != '#'))
          fail_line(path, line, "malformed face corner " + excerpt({q, size_t(tok_end - q)}));
        (texcoord == kNoTexcoord ? line_without_texcoords : line_with_texcoords) = line;
        poly_texcoords.push_back(texcoord);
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
      add_polygon(corner_texcoords, poly_texcoords);
    }
  }

  const uint64_t nverts = mesh.vertex_count();
  if (nverts == 0) fail(path, "no vertices");
  if (max_index > nverts)
    fail_line(path, max_index_line,
              "face index " + std::to_string(max_index) + " is past the " + std::to_string(nverts) +
                  " vertices");
  // Texture coordinates only when every corner has one: a file that gives them to some faces
  // only is read as before, without them.
  if (line_with_texcoords != 0 && line_without_texcoords == 0) {
    if (max_texcoord > texcoords.size() / 2)
      fail_line(path, max_texcoord_line,
                "texture coordinate index " + std::to_string(max_texcoord) + " is past the " +
                    std::to_string(texcoords.size() / 2) + " texture coordinates");
    mesh.corner_uvs.resize(2 * corner_texcoords.size());
    for (size_t c = 0; c < corner_texcoords.size(); ++c) {
      mesh.corner_uvs[2 * c] = texcoords[2 * size_t(corner_texcoords[c])];
      mesh.corner_uvs[2 * c + 1] = texcoords[2 * size_t(corner_texcoords[c]) + 1];
    }
  }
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
using detail::check_texture_coordinates;
using detail::Writer;

void write_obj(const std::string& path, const float* xyz, size_t vertex_count,
               const std::vector<uint32_t>& faces, const TextureCoordinates* uvs) {
  check_frame(path, xyz, vertex_count, faces);
  if (uvs) check_texture_coordinates(path, *uvs, faces.size());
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
  if (uvs) {
    for (size_t e = 0; e < uvs->uv.size(); e += 2) {
      out += "vt ";
      append_g9(out, uvs->uv[e]);
      out += ' ';
      append_g9(out, uvs->uv[e + 1]);
      out += '\n';
      w.maybe_flush();
    }
  }
  for (size_t i = 0; i < faces.size(); i += 3) {
    out += 'f';
    for (size_t k = 0; k < 3; ++k) {
      out += ' ';
      append_uint(out, uint64_t(faces[i + k]) + 1);
      if (uvs) {
        out += '/';
        append_uint(out, uint64_t(uvs->corners[i + k]) + 1);
      }
    }
    out += '\n';
    w.maybe_flush();
  }
  w.finish();
}

}  // namespace ltmc::meshio
