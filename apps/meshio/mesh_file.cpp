#include "mesh_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <string_view>
#include <utility>

namespace ltmc::meshio {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& msg) {
  throw MeshFileError(path + ": " + msg);
}

[[noreturn]] void fail_line(const std::string& path, size_t line, const std::string& msg) {
  throw MeshFileError(path + ": line " + std::to_string(line) + ": " + msg);
}

// File bytes can be anything; keep quoted excerpts short and on one printable line.
std::string excerpt(std::string_view s) {
  const size_t n = std::min<size_t>(s.size(), 40);
  std::string out = "'";
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (s.size() > n) out += "...";
  return out + "'";
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

std::string read_whole_file(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string data;
  // Size hint only; the read loop below is what counts (the file may be a pipe or change).
  if (std::fseek(f.get(), 0, SEEK_END) == 0) {
    const long size = std::ftell(f.get());
    if (size > 0) data.reserve(static_cast<size_t>(size) + 1);
    std::rewind(f.get());
  }
  char buf[1 << 16];
  for (;;) {
    const size_t n = std::fread(buf, 1, sizeof buf, f.get());
    data.append(buf, n);
    if (n < sizeof buf) break;
  }
  if (std::ferror(f.get())) fail(path, std::string("read error: ") + std::strerror(errno));
  return data;
}

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

const char* skip_spaces(const char* p, const char* end) {
  while (p < end && is_space(*p)) ++p;
  return p;
}

const char* token_end(const char* p, const char* end) {
  while (p < end && !is_space(*p)) ++p;
  return p;
}

// Parses a real number at p. Returns the end of the number, or nullptr if there is none.
const char* parse_real(const char* p, const char* end, double& value) {
  const char* s = p;
  if (s < end && *s == '+') {  // from_chars rejects an explicit '+'
    ++s;
    if (s < end && *s == '-') return nullptr;
  }
  const auto r = std::from_chars(s, end, value);
  if (r.ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod gives +-inf (rejected by the caller) or a tiny value.
    const std::string tok(s, r.ptr);
    value = std::strtod(tok.c_str(), nullptr);
  } else if (r.ec != std::errc()) {
    return nullptr;
  }
  return r.ptr;
}

const char* parse_int(const char* p, const char* end, int64_t& value) {
  const char* s = p;
  if (s < end && *s == '+') {
    ++s;
    if (s < end && *s == '-') return nullptr;
  }
  const auto r = std::from_chars(s, end, value);
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

void add_polygon(std::vector<uint32_t>& faces, const std::vector<uint32_t>& poly) {
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    faces.push_back(poly[0]);
    faces.push_back(poly[i]);
    faces.push_back(poly[i + 1]);
  }
}

// ---------------------------------------------------------------------------------------------
// OBJ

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

// ---------------------------------------------------------------------------------------------
// PLY

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

bool parse_type(std::string_view s, Type& t) {
  static const struct { const char* name; Type type; } names[] = {
      {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64},
  };
  for (const auto& n : names) {
    if (s == n.name) {
      t = n.type;
      return true;
    }
  }
  return false;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 1;
}

bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string name;
  bool is_list = false;
  Type type = Type::f32;        // value type, or list item type
  Type count_type = Type::u8;   // list length type
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
};

enum class Format { none, ascii, binary_le, binary_be };

// Assembles n bytes in file byte order, so the result is host-independent.
uint64_t load_bits(const char* p, size_t n, bool big_endian) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  uint64_t v = 0;
  if (big_endian) {
    for (size_t i = 0; i < n; ++i) v = (v << 8) | b[i];
  } else {
    for (size_t i = n; i-- > 0;) v = (v << 8) | b[i];
  }
  return v;
}

double bits_to_double(Type t, uint64_t u) {
  switch (t) {
    case Type::i8: return static_cast<int8_t>(static_cast<uint8_t>(u));
    case Type::u8: return static_cast<uint8_t>(u);
    case Type::i16: return static_cast<int16_t>(static_cast<uint16_t>(u));
    case Type::u16: return static_cast<uint16_t>(u);
    case Type::i32: return static_cast<int32_t>(static_cast<uint32_t>(u));
    case Type::u32: return static_cast<uint32_t>(u);
    case Type::f32: {
      const auto w = static_cast<uint32_t>(u);
      float f;
      std::memcpy(&f, &w, sizeof f);
      return f;
    }
    case Type::f64: {
      double d;
      std::memcpy(&d, &u, sizeof d);
      return d;
    }
  }
  return 0;
}

// Only called for integer types.
int64_t bits_to_int(Type t, uint64_t u) {
  switch (t) {
    case Type::i8: return static_cast<int8_t>(static_cast<uint8_t>(u));
    case Type::u8: return static_cast<uint8_t>(u);
    case Type::i16: return static_cast<int16_t>(static_cast<uint16_t>(u));
    case Type::u16: return static_cast<uint16_t>(u);
    case Type::i32: return static_cast<int32_t>(static_cast<uint32_t>(u));
    case Type::u32: return static_cast<uint32_t>(u);
    default: return 0;
  }
}

std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> words;
  const char* p = s.data();
  const char* const end = p + s.size();
  for (;;) {
    p = skip_spaces(p, end);
    if (p == end) break;
    const char* e = token_end(p, end);
    words.emplace_back(p, size_t(e - p));
    p = e;
  }
  return words;
}

class PlyReader {
 public:
  PlyReader(const std::string& path, const std::string& data)
      : path_(path), p_(data.data()), end_(data.data() + data.size()) {}

  MeshData read() {
    parse_header();
    check_layout();
    if (format_ == Format::ascii) read_ascii_body();
    else read_binary_body();

    const uint64_t nverts = mesh_.vertex_count();
    if (nverts == 0) fail(path_, "no vertices");
    if (have_max_ && max_index_ >= nverts) {
      const std::string msg = "face index " + std::to_string(max_index_) + " is past the " +
                              std::to_string(nverts) + " vertices";
      if (format_ == Format::ascii) fail_line(path_, max_index_where_, msg);
      fail(path_, "face " + std::to_string(max_index_where_) + ": " + msg);
    }
    return std::move(mesh_);
  }

 private:
  const std::string& path_;
  const char* p_;
  const char* const end_;
  size_t line_ = 0;
  Format format_ = Format::none;
  std::vector<Element> elems_;
  size_t vertex_elem_ = SIZE_MAX, face_elem_ = SIZE_MAX;
  size_t px_ = 0, py_ = 0, pz_ = 0, pf_ = 0;  // property positions within their elements
  size_t pr_ = SIZE_MAX, pg_ = SIZE_MAX, pb_ = SIZE_MAX;  // colour, if all three are present
  MeshData mesh_;
  std::vector<uint32_t> poly_;
  // Faces may come before vertices, so indices are checked at the end.
  bool have_max_ = false;
  uint64_t max_index_ = 0;
  uint64_t max_index_where_ = 0;  // ascii: line, binary: face number

  std::string_view next_line() {
    ++line_;
    const char* eol =
        static_cast<const char*>(std::memchr(p_, '\n', static_cast<size_t>(end_ - p_)));
    if (!eol) eol = end_;
    std::string_view ln(p_, size_t(eol - p_));
    p_ = eol < end_ ? eol + 1 : end_;
    return ln;
  }

  void parse_header() {
    const auto magic = split_words(next_line());
    if (magic.size() != 1 || magic[0] != "ply") fail(path_, "not a PLY file (first line is not 'ply')");
    for (;;) {
      if (p_ == end_) fail(path_, "PLY header has no end_header line");
      const auto w = split_words(next_line());
      if (w.empty()) continue;
      if (w[0] == "end_header") break;
      if (w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "format") {
        if (w.size() < 2) fail_line(path_, line_, "format line without a format");
        if (w[1] == "ascii") format_ = Format::ascii;
        else if (w[1] == "binary_little_endian") format_ = Format::binary_le;
        else if (w[1] == "binary_big_endian") format_ = Format::binary_be;
        else fail_line(path_, line_, "unknown PLY format " + excerpt(w[1]));
      } else if (w[0] == "element") {
        if (w.size() != 3) fail_line(path_, line_, "element line needs a name and a count");
        Element e;
        e.name = std::string(w[1]);
        const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
        if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size())
          fail_line(path_, line_, "malformed element count " + excerpt(w[2]));
        elems_.push_back(std::move(e));
      } else if (w[0] == "property") {
        if (elems_.empty()) fail_line(path_, line_, "property before any element");
        Property prop;
        if (w.size() >= 2 && w[1] == "list") {
          if (w.size() != 5) fail_line(path_, line_, "list property needs two types and a name");
          prop.is_list = true;
          if (!parse_type(w[2], prop.count_type) || !parse_type(w[3], prop.type))
            fail_line(path_, line_, "unknown property type");
          if (!is_integer(prop.count_type))
            fail_line(path_, line_, "list length type must be an integer type");
          prop.name = std::string(w[4]);
        } else {
          if (w.size() != 3) fail_line(path_, line_, "property line needs a type and a name");
          if (!parse_type(w[1], prop.type))
            fail_line(path_, line_, "unknown property type " + excerpt(w[1]));
          prop.name = std::string(w[2]);
        }
        elems_.back().props.push_back(std::move(prop));
      } else {
        fail_line(path_, line_, "unknown PLY header line " + excerpt(w[0]));
      }
    }
    if (format_ == Format::none) fail(path_, "PLY header has no format line");
  }

  void check_layout() {
    for (size_t i = 0; i < elems_.size(); ++i) {
      const Element& e = elems_[i];
      if (e.name == "vertex" || e.name == "face") {
        size_t& slot = e.name == "vertex" ? vertex_elem_ : face_elem_;
        if (slot != SIZE_MAX) fail(path_, "more than one '" + e.name + "' element");
        slot = i;
      }
    }
    if (vertex_elem_ == SIZE_MAX) fail(path_, "PLY header has no vertex element");
    const Element& ve = elems_[vertex_elem_];
    auto find_scalar = [&](const char* name) {
      for (size_t j = 0; j < ve.props.size(); ++j) {
        if (ve.props[j].name == name) {
          if (ve.props[j].is_list) fail(path_, std::string("vertex property ") + name + " is a list");
          return j;
        }
      }
      fail(path_, std::string("vertex element has no ") + name + " property");
    };
    px_ = find_scalar("x");
    py_ = find_scalar("y");
    pz_ = find_scalar("z");
    for (size_t j = 0; j < ve.props.size(); ++j) {
      if (ve.props[j].is_list) continue;
      if (ve.props[j].name == "red") pr_ = j;
      if (ve.props[j].name == "green") pg_ = j;
      if (ve.props[j].name == "blue") pb_ = j;
    }
    if (pr_ == SIZE_MAX || pg_ == SIZE_MAX || pb_ == SIZE_MAX) pr_ = pg_ = pb_ = SIZE_MAX;
    if (face_elem_ != SIZE_MAX) {
      const Element& fe = elems_[face_elem_];
      size_t j = 0;
      while (j < fe.props.size() && fe.props[j].name != "vertex_indices" &&
             fe.props[j].name != "vertex_index")
        ++j;
      if (j == fe.props.size()) fail(path_, "face element has no vertex_indices property");
      if (!fe.props[j].is_list || !is_integer(fe.props[j].type))
        fail(path_, "face vertex_indices must be a list of integers");
      pf_ = j;
    }

    // Lower bound of the body size (each binary value takes its size, each ascii value at least
    // a byte), so a lying header cannot make us allocate or loop far beyond the file.
    const bool ascii = format_ == Format::ascii;
    uint64_t budget = static_cast<uint64_t>(end_ - p_);
    for (size_t i = 0; i < elems_.size(); ++i) {
      const Element& e = elems_[i];
      if (e.count == 0) continue;
      if (e.props.empty()) fail(path_, "element '" + e.name + "' has no properties");
      uint64_t min_size = 0;
      for (size_t j = 0; j < e.props.size(); ++j) {
        const Property& prop = e.props[j];
        min_size += ascii ? 1 : type_size(prop.is_list ? prop.count_type : prop.type);
        if (i == face_elem_ && j == pf_) min_size += 3 * (ascii ? 1 : type_size(prop.type));
      }
      if (e.count > budget / min_size)
        fail(path_, "file is truncated or its header is wrong: it claims " + std::to_string(e.count) +
                        " '" + e.name + "' elements but only " + std::to_string(end_ - p_) +
                        " bytes of data follow the header");
      budget -= e.count * min_size;
    }
    mesh_.positions.reserve(3 * ve.count);
    if (pr_ != SIZE_MAX) mesh_.colors.reserve(3 * ve.count);
    if (face_elem_ != SIZE_MAX) mesh_.faces.reserve(3 * elems_[face_elem_].count);
  }

  void add_vertex(const double (&c)[3], const double (&rgb)[3], uint64_t k) {
    for (double v : c) {
      if (!std::isfinite(v)) {
        if (format_ == Format::ascii) fail_line(path_, line_, "vertex coordinate is not finite");
        fail(path_, "vertex " + std::to_string(k) + ": coordinate is not finite");
      }
      mesh_.positions.push_back(v);
    }
    if (pr_ == SIZE_MAX) return;
    const Element& ve = elems_[vertex_elem_];
    const size_t slots[3] = {pr_, pg_, pb_};
    for (int i = 0; i < 3; ++i) {
      const double v = is_integer(ve.props[slots[i]].type) ? rgb[i] : rgb[i] * 255;
      mesh_.colors.push_back(uint8_t(std::isfinite(v) ? std::lround(std::clamp(v, 0.0, 255.0)) : 0));
    }
  }

  // Where vertex property j goes: 0..2 a coordinate, 3..5 a colour channel, -1 nowhere.
  int vertex_slot(size_t j) const {
    if (j == px_) return 0;
    if (j == py_) return 1;
    if (j == pz_) return 2;
    if (j == pr_) return 3;
    if (j == pg_) return 4;
    if (j == pb_) return 5;
    return -1;
  }

  void add_face(uint64_t k) {
    if (poly_.size() < 3) {
      const std::string msg =
          "face has " + std::to_string(poly_.size()) + " corners, at least 3 are needed";
      if (format_ == Format::ascii) fail_line(path_, line_, msg);
      fail(path_, "face " + std::to_string(k) + ": " + msg);
    }
    add_polygon(mesh_.faces, poly_);
  }

  void add_corner(int64_t idx, uint64_t k) {
    const uint64_t where = format_ == Format::ascii ? line_ : k;
    if (idx < 0) {
      const std::string msg = "negative face index " + std::to_string(idx);
      if (format_ == Format::ascii) fail_line(path_, line_, msg);
      fail(path_, "face " + std::to_string(k) + ": " + msg);
    }
    const auto u = static_cast<uint64_t>(idx);
    if (!have_max_ || u > max_index_) {
      have_max_ = true;
      max_index_ = u;
      max_index_where_ = where;
    }
    // Values above uint32 are certainly past the vertices and reported at the end.
    poly_.push_back(static_cast<uint32_t>(std::min<uint64_t>(u, UINT32_MAX)));
  }

  // --- ascii ---

  void read_ascii_body() {
    for (size_t i = 0; i < elems_.size(); ++i) {
      const Element& e = elems_[i];
      for (uint64_t k = 0; k < e.count; ++k) {
        std::string_view ln;
        do {
          if (p_ == end_)
            fail(path_, "unexpected end of file: expected " + std::to_string(e.count) + " '" +
                            e.name + "' elements, found " + std::to_string(k));
          ln = next_line();
        } while (skip_spaces(ln.data(), ln.data() + ln.size()) == ln.data() + ln.size());
        if (i == vertex_elem_) read_ascii_vertex(e, ln, k);
        else if (i == face_elem_) read_ascii_face(e, ln, k);
      }
    }
  }

  // Returns the next word of the line, failing if there is none.
  std::string_view word(const char*& q, const char* end, const Element& e) {
    q = skip_spaces(q, end);
    if (q == end) fail_line(path_, line_, "too few values for a '" + e.name + "' element");
    const char* s = q;
    q = token_end(q, end);
    return {s, size_t(q - s)};
  }

  int64_t ascii_int(std::string_view w) {
    int64_t v;
    const char* r = parse_int(w.data(), w.data() + w.size(), v);
    if (!r || r != w.data() + w.size()) fail_line(path_, line_, "malformed integer " + excerpt(w));
    return v;
  }

  int64_t ascii_count(std::string_view w) {
    const int64_t n = ascii_int(w);
    if (n < 0) fail_line(path_, line_, "negative list length " + std::to_string(n));
    return n;
  }

  void read_ascii_vertex(const Element& e, std::string_view ln, uint64_t k) {
    const char* q = ln.data();
    const char* const end = q + ln.size();
    double c[3] = {0, 0, 0}, rgb[3] = {0, 0, 0};
    for (size_t j = 0; j < e.props.size(); ++j) {
      const Property& prop = e.props[j];
      const std::string_view w = word(q, end, e);
      const int slot = prop.is_list ? -1 : vertex_slot(j);
      if (prop.is_list) {
        for (int64_t n = ascii_count(w); n > 0; --n) word(q, end, e);
      } else if (slot >= 0) {
        double v;
        const char* r = parse_real(w.data(), w.data() + w.size(), v);
        if (!r || r != w.data() + w.size()) fail_line(path_, line_, "malformed number " + excerpt(w));
        (slot < 3 ? c[slot] : rgb[slot - 3]) = v;
      }
    }
    add_vertex(c, rgb, k);
  }

  void read_ascii_face(const Element& e, std::string_view ln, uint64_t k) {
    const char* q = ln.data();
    const char* const end = q + ln.size();
    for (size_t j = 0; j < e.props.size(); ++j) {
      const Property& prop = e.props[j];
      const std::string_view w = word(q, end, e);
      if (!prop.is_list) continue;
      const int64_t n = ascii_count(w);
      if (j == pf_) poly_.clear();
      for (int64_t c = 0; c < n; ++c) {
        const std::string_view iw = word(q, end, e);
        if (j == pf_) add_corner(ascii_int(iw), k);
      }
    }
    add_face(k);
  }

  // --- binary ---

  void need(uint64_t n, const Element& e, uint64_t k) {
    if (n > static_cast<uint64_t>(end_ - p_))
      fail(path_, "file is truncated in '" + e.name + "' element " + std::to_string(k) + " of " +
                      std::to_string(e.count));
  }

  void read_binary_body() {
    const bool big = format_ == Format::binary_be;
    for (size_t i = 0; i < elems_.size(); ++i) {
      const Element& e = elems_[i];
      const bool is_vertex = i == vertex_elem_, is_face = i == face_elem_;
      bool fixed = true;
      uint64_t item_size = 0;
      for (const Property& prop : e.props) {
        fixed = fixed && !prop.is_list;
        item_size += type_size(prop.type);
      }
      if (!is_vertex && !is_face && fixed) {  // skip in one step; count * size was bounded above
        need(e.count * item_size, e, 0);
        p_ += e.count * item_size;
        continue;
      }
      for (uint64_t k = 0; k < e.count; ++k) {
        double c[3] = {0, 0, 0}, rgb[3] = {0, 0, 0};
        if (is_face) poly_.clear();
        for (size_t j = 0; j < e.props.size(); ++j) {
          const Property& prop = e.props[j];
          if (!prop.is_list) {
            const size_t sz = type_size(prop.type);
            need(sz, e, k);
            const int slot = is_vertex ? vertex_slot(j) : -1;
            if (slot >= 0) (slot < 3 ? c[slot] : rgb[slot - 3]) = bits_to_double(prop.type, load_bits(p_, sz, big));
            p_ += sz;
            continue;
          }
          const size_t csz = type_size(prop.count_type);
          need(csz, e, k);
          const int64_t n = bits_to_int(prop.count_type, load_bits(p_, csz, big));
          p_ += csz;
          if (n < 0)
            fail(path_, "'" + e.name + "' element " + std::to_string(k) + ": negative list length");
          const size_t isz = type_size(prop.type);
          if (static_cast<uint64_t>(n) > static_cast<uint64_t>(end_ - p_) / isz) need(UINT64_MAX, e, k);
          if (is_face && j == pf_) {
            for (int64_t m = 0; m < n; ++m, p_ += isz)
              add_corner(bits_to_int(prop.type, load_bits(p_, isz, big)), k);
          } else {
            p_ += static_cast<uint64_t>(n) * isz;
          }
        }
        if (is_vertex) add_vertex(c, rgb, k);
        if (is_face) add_face(k);
      }
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Writing

void check_frame(const std::string& path, const float* xyz, size_t vertex_count,
                 const std::vector<uint32_t>& faces) {
  if (faces.size() % 3 != 0)
    fail(path, "face list length " + std::to_string(faces.size()) + " is not a multiple of 3");
  if (vertex_count > 0 && !xyz) fail(path, "no vertex data");
  for (size_t i = 0; i < 3 * vertex_count; ++i) {
    if (!std::isfinite(xyz[i]))
      fail(path, "vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
  }
  for (uint32_t f : faces) {
    if (f >= vertex_count)
      fail(path, "face index " + std::to_string(f) + " is past the " + std::to_string(vertex_count) +
                     " vertices");
  }
}

class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "wb"), &std::fclose) {
    if (!f_) fail(path_, std::string("cannot open for writing: ") + std::strerror(errno));
    buf_.reserve(kChunk + 256);
  }
  std::string& buf() { return buf_; }
  void maybe_flush() {
    if (buf_.size() >= kChunk) flush();
  }
  void finish() {
    flush();
    std::FILE* f = f_.release();
    const bool err = std::ferror(f) != 0;
    if (std::fclose(f) != 0 || err) fail(path_, std::string("write error: ") + std::strerror(errno));
  }

 private:
  static constexpr size_t kChunk = 1 << 20;
  const std::string& path_;
  FilePtr f_;
  std::string buf_;

  void flush() {
    if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_.get()) != buf_.size())
      fail(path_, std::string("write error: ") + std::strerror(errno));
    buf_.clear();
  }
};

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

void append_le32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

}  // namespace

MeshData read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply")
    fail(path, "unknown mesh file extension " + excerpt(ext) + " (expected .obj or .ply)");
  const std::string data = read_whole_file(path);
  if (ext == ".obj") return parse_obj(path, data);
  return PlyReader(path, data).read();
}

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

void write_ply(const std::string& path, const float* xyz, size_t vertex_count,
               const std::vector<uint32_t>& faces, const uint8_t* rgb) {
  check_frame(path, xyz, vertex_count, faces);
  if (vertex_count > static_cast<size_t>(std::numeric_limits<int32_t>::max()))
    fail(path, "too many vertices for int face indices");
  Writer w(path);
  std::string& out = w.buf();
  out += "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertex_count) +
         "\nproperty float x\nproperty float y\nproperty float z\n" +
         (rgb ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "") + "element face " +
         std::to_string(faces.size() / 3) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < 3 * vertex_count; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &xyz[i], sizeof bits);
    append_le32(out, bits);
    if (i % 3 == 2) {
      if (rgb) out.append(reinterpret_cast<const char*>(rgb + i - 2), 3);
      w.maybe_flush();
    }
  }
  for (size_t i = 0; i < faces.size(); i += 3) {
    out += static_cast<char>(3);
    for (size_t k = 0; k < 3; ++k) append_le32(out, faces[i + k]);
    w.maybe_flush();
  }
  w.finish();
}

}  // namespace ltmc::meshio
