#include "ply_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>

#include "mesh_file_common.h"
#include "text_scan.h"

namespace ltmc::meshio {
namespace detail {
namespace {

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

double bits_to_double(Type t, uint64_t u) {
  switch (t) {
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
    default:  // every integer of up to 32 bits is exact in a double
      return static_cast<double>(bits_to_int(t, u));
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
    finish_texture_coordinates();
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
  // Texture coordinates: per vertex (s t, or u v) or per face corner (a float list "texcoord",
  // u v per corner); the face list wins when a file has both.
  size_t ps_ = SIZE_MAX, pt_ = SIZE_MAX, ptc_ = SIZE_MAX;
  double vertex_uv_[2] = {0, 0};    // the vertex being read
  std::vector<double> vertex_uvs_;  // 2 per vertex
  std::vector<double> poly_uvs_;    // the face being read: 2 per corner
  std::vector<double> face_corner_uvs_;  // 2 per corner of the fanned faces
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
        elems_.back().props.push_back(parse_property(w));
      } else {
        fail_line(path_, line_, "unknown PLY header line " + excerpt(w[0]));
      }
    }
    if (format_ == Format::none) fail(path_, "PLY header has no format line");
  }

  // The words of a "property" line: "property TYPE NAME" or "property list COUNT_TYPE TYPE NAME".
  Property parse_property(const std::vector<std::string_view>& w) {
    Property prop;
    if (w.size() >= 2 && w[1] == "list") {
      if (w.size() != 5) fail_line(path_, line_, "list property needs two types and a name");
      prop.is_list = true;
      if (!parse_type(w[2], prop.count_type) || !parse_type(w[3], prop.type))
        fail_line(path_, line_, "unknown property type");
      if (!is_integer(prop.count_type)) fail_line(path_, line_, "list length type must be an integer type");
      prop.name = std::string(w[4]);
    } else {
      if (w.size() != 3) fail_line(path_, line_, "property line needs a type and a name");
      if (!parse_type(w[1], prop.type)) fail_line(path_, line_, "unknown property type " + excerpt(w[1]));
      prop.name = std::string(w[2]);
    }
    return prop;
  }

  // After the header, before the body: where the vertex and face data are, and whether the body
  // can be as large as the header claims. Reserves the mesh only once that is known.
  void check_layout() {
    find_vertex_and_face_elements();
    find_vertex_properties();
    if (face_elem_ != SIZE_MAX) find_face_indices();
    check_body_size();
    const Element& ve = elems_[vertex_elem_];
    mesh_.positions.reserve(3 * ve.count);
    if (pr_ != SIZE_MAX) mesh_.colors.reserve(3 * ve.count);
    if (face_elem_ != SIZE_MAX) mesh_.faces.reserve(3 * elems_[face_elem_].count);
  }

  void find_vertex_and_face_elements() {
    for (size_t i = 0; i < elems_.size(); ++i) {
      const Element& e = elems_[i];
      if (e.name == "vertex" || e.name == "face") {
        size_t& slot = e.name == "vertex" ? vertex_elem_ : face_elem_;
        if (slot != SIZE_MAX) fail(path_, "more than one '" + e.name + "' element");
        slot = i;
      }
    }
    if (vertex_elem_ == SIZE_MAX) fail(path_, "PLY header has no vertex element");
  }

  // Coordinates x, y, z are required; a colour is read only if red, green and blue are all there.
  void find_vertex_properties() {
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
    static const char* const kNames[][2] = {{"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}};
    for (const auto& pair : kNames) {
      size_t s = SIZE_MAX, t = SIZE_MAX;
      for (size_t j = 0; j < ve.props.size(); ++j) {
        if (ve.props[j].is_list) continue;
        if (ve.props[j].name == pair[0]) s = j;
        if (ve.props[j].name == pair[1]) t = j;
      }
      if (s != SIZE_MAX && t != SIZE_MAX && ps_ == SIZE_MAX) ps_ = s, pt_ = t;
    }
  }

  void find_face_indices() {
    const Element& fe = elems_[face_elem_];
    size_t j = 0;
    while (j < fe.props.size() && fe.props[j].name != "vertex_indices" && fe.props[j].name != "vertex_index") ++j;
    if (j == fe.props.size()) fail(path_, "face element has no vertex_indices property");
    if (!fe.props[j].is_list || !is_integer(fe.props[j].type))
      fail(path_, "face vertex_indices must be a list of integers");
    pf_ = j;
    for (size_t k = 0; k < fe.props.size(); ++k)
      if (fe.props[k].is_list && fe.props[k].name == "texcoord") ptc_ = k;
  }

  // Lower bound of the body size (each binary value takes its size, each ascii value at least
  // a byte), so a lying header cannot make us allocate or loop far beyond the file.
  void check_body_size() {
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
  }

  void add_vertex(const double (&c)[3], const double (&rgb)[3], uint64_t k) {
    for (double v : c) {
      if (!std::isfinite(v)) {
        if (format_ == Format::ascii) fail_line(path_, line_, "vertex coordinate is not finite");
        fail(path_, "vertex " + std::to_string(k) + ": coordinate is not finite");
      }
      mesh_.positions.push_back(v);
    }
    if (ps_ != SIZE_MAX) {
      for (double v : vertex_uv_) {
        if (!std::isfinite(v)) {
          if (format_ == Format::ascii) fail_line(path_, line_, "texture coordinate is not finite");
          fail(path_, "vertex " + std::to_string(k) + ": texture coordinate is not finite");
        }
        vertex_uvs_.push_back(v);
      }
    }
    if (pr_ == SIZE_MAX) return;
    const Element& ve = elems_[vertex_elem_];
    const size_t slots[3] = {pr_, pg_, pb_};
    for (int i = 0; i < 3; ++i) {
      const double v = is_integer(ve.props[slots[i]].type) ? rgb[i] : rgb[i] * 255;
      mesh_.colors.push_back(uint8_t(std::isfinite(v) ? std::lround(std::clamp(v, 0.0, 255.0)) : 0));
    }
  }

  // Where vertex property j goes: 0..2 a coordinate, 3..5 a colour channel, 6..7 a texture
  // coordinate, -1 nowhere.
  int vertex_slot(size_t j) const {
    if (j == ps_) return 6;
    if (j == pt_) return 7;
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
    if (ptc_ == SIZE_MAX) return;
    if (poly_uvs_.size() != 2 * poly_.size()) {
      const std::string msg = "texcoord holds " + std::to_string(poly_uvs_.size()) + " values for " +
                              std::to_string(poly_.size()) + " corners (2 per corner)";
      if (format_ == Format::ascii) fail_line(path_, line_, msg);
      fail(path_, "face " + std::to_string(k) + ": " + msg);
    }
    for (double v : poly_uvs_)
      if (!std::isfinite(v)) {
        if (format_ == Format::ascii) fail_line(path_, line_, "texture coordinate is not finite");
        fail(path_, "face " + std::to_string(k) + ": texture coordinate is not finite");
      }
    for (size_t i = 1; i + 1 < poly_.size(); ++i)  // fanned as add_polygon fans the corners
      for (size_t corner : {size_t(0), i, i + 1})
        face_corner_uvs_.insert(face_corner_uvs_.end(), {poly_uvs_[2 * corner], poly_uvs_[2 * corner + 1]});
  }

  void finish_texture_coordinates() {
    if (ptc_ != SIZE_MAX) {
      mesh_.corner_uvs = std::move(face_corner_uvs_);
    } else if (ps_ != SIZE_MAX) {
      mesh_.corner_uvs.resize(2 * mesh_.faces.size());
      for (size_t c = 0; c < mesh_.faces.size(); ++c) {
        mesh_.corner_uvs[2 * c] = vertex_uvs_[2 * size_t(mesh_.faces[c])];
        mesh_.corner_uvs[2 * c + 1] = vertex_uvs_[2 * size_t(mesh_.faces[c]) + 1];
      }
    }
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
        (slot < 3 ? c[slot] : slot < 6 ? rgb[slot - 3] : vertex_uv_[slot - 6]) = v;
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
      if (j == ptc_) poly_uvs_.clear();
      for (int64_t c = 0; c < n; ++c) {
        const std::string_view iw = word(q, end, e);
        if (j == pf_) add_corner(ascii_int(iw), k);
        if (j == ptc_) {
          double v;
          const char* r = parse_real(iw.data(), iw.data() + iw.size(), v);
          if (!r || r != iw.data() + iw.size()) fail_line(path_, line_, "malformed number " + excerpt(iw));
          poly_uvs_.push_back(v);
        }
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
      for (uint64_t k = 0; k < e.count; ++k) read_binary_element(e, k, is_vertex, is_face, big);
    }
  }

  // Element k of e; only the vertex and face elements keep what they read.
  void read_binary_element(const Element& e, uint64_t k, bool is_vertex, bool is_face, bool big) {
    double c[3] = {0, 0, 0}, rgb[3] = {0, 0, 0};
    if (is_face) poly_.clear();
    for (size_t j = 0; j < e.props.size(); ++j) {
      const Property& prop = e.props[j];
      if (!prop.is_list) {
        const size_t sz = type_size(prop.type);
        need(sz, e, k);
        const int slot = is_vertex ? vertex_slot(j) : -1;
        if (slot >= 0)
          (slot < 3 ? c[slot] : slot < 6 ? rgb[slot - 3] : vertex_uv_[slot - 6]) =
              bits_to_double(prop.type, load_bits(p_, sz, big));
        p_ += sz;
        continue;
      }
      const size_t csz = type_size(prop.count_type);
      need(csz, e, k);
      const int64_t n = bits_to_int(prop.count_type, load_bits(p_, csz, big));
      p_ += csz;
      if (n < 0) fail(path_, "'" + e.name + "' element " + std::to_string(k) + ": negative list length");
      const size_t isz = type_size(prop.type);
      if (static_cast<uint64_t>(n) > static_cast<uint64_t>(end_ - p_) / isz) need(UINT64_MAX, e, k);
      if (is_face && j == pf_) {
        for (int64_t m = 0; m < n; ++m, p_ += isz) add_corner(bits_to_int(prop.type, load_bits(p_, isz, big)), k);
      } else if (is_face && j == ptc_) {
        poly_uvs_.clear();
        for (int64_t m = 0; m < n; ++m, p_ += isz) poly_uvs_.push_back(bits_to_double(prop.type, load_bits(p_, isz, big)));
      } else {
        p_ += static_cast<uint64_t>(n) * isz;
      }
    }
    if (is_vertex) add_vertex(c, rgb, k);
    if (is_face) add_face(k);
  }
};

}  // namespace

MeshData parse_ply(const std::string& path, const std::string& data) { return PlyReader(path, data).read(); }

}  // namespace detail

namespace {

void append_le32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

}  // namespace

using detail::check_frame;
using detail::fail;
using detail::Writer;

void write_ply(const std::string& path, const float* xyz, size_t vertex_count,
               const std::vector<uint32_t>& faces, const uint8_t* rgb, const float* uv_per_vertex) {
  check_frame(path, xyz, vertex_count, faces);
  if (uv_per_vertex)
    for (size_t i = 0; i < 2 * vertex_count; ++i)
      if (!std::isfinite(uv_per_vertex[i])) fail(path, "a texture coordinate is not finite");
  if (vertex_count > static_cast<size_t>(std::numeric_limits<int32_t>::max()))
    fail(path, "too many vertices for int face indices");
  Writer w(path);
  std::string& out = w.buf();
  out += "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertex_count) +
         "\nproperty float x\nproperty float y\nproperty float z\n" +
         (rgb ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "") +
         (uv_per_vertex ? "property float s\nproperty float t\n" : "") + "element face " +
         std::to_string(faces.size() / 3) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < 3 * vertex_count; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &xyz[i], sizeof bits);
    append_le32(out, bits);
    if (i % 3 == 2) {
      if (rgb) out.append(reinterpret_cast<const char*>(rgb + i - 2), 3);
      if (uv_per_vertex)
        for (size_t k = 0; k < 2; ++k) {
          std::memcpy(&bits, &uv_per_vertex[2 * (i / 3) + k], sizeof bits);
          append_le32(out, bits);
        }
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
