#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "frame_list.h"
#include "mesh_file.h"
#include "temp_dir.h"

using namespace ltmc::meshio;
namespace fs = std::filesystem;
using ltmc::test::TempDir;
using ltmc::test::write_file;

namespace {

std::string bytes(std::initializer_list<int> list) {
  std::string s;
  for (int b : list) s += static_cast<char>(b);
  return s;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Runs f, which must throw MeshFileError; returns what().
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const MeshFileError& e) {
    return e.what();
  }
  return "<no MeshFileError thrown>";
}

// The message must be one line starting with the path.
void check_read_error(const std::string& path, const std::string& expected_part) {
  const std::string msg = error_of([&] { read_mesh(path); });
  INFO(msg);
  CHECK(starts_with(msg, path + ": "));
  CHECK(msg.find('\n') == std::string::npos);
  CHECK(msg.find(expected_part) != std::string::npos);
}

std::vector<uint32_t> u32(std::initializer_list<uint32_t> l) { return l; }

}  // namespace

TEST_CASE("natural order: digit runs compare by value, ties byte-wise", "[meshio]") {
  CHECK(natural_less("2.obj", "10.obj"));
  CHECK_FALSE(natural_less("10.obj", "2.obj"));
  CHECK(natural_less("mesh_0009", "mesh_0010"));
  CHECK(natural_less("a", "b"));
  CHECK(natural_less("frame", "frame1"));
  CHECK(natural_less("x99", "x123456789012345678901234567890"));  // longer than 64 bits
  CHECK_FALSE(natural_less("same", "same"));
  // "01" and "1" are equal by value; the byte-wise tie-break orders them.
  CHECK(natural_less("01", "1") != natural_less("1", "01"));
  CHECK(natural_less("01", "1"));

  std::vector<std::string> names = {"f10.obj", "f9.obj", "f1.obj", "F2.obj", "f0010b", "f010a", "f2.obj"};
  std::sort(names.begin(), names.end(), natural_less);
  // "f10.obj" < "f010a": equal numbers, then '.' < 'a'.
  CHECK(names == std::vector<std::string>{"F2.obj", "f1.obj", "f2.obj", "f9.obj", "f10.obj", "f010a", "f0010b"});
}

TEST_CASE("directory listing: .obj/.ply files sorted naturally", "[meshio]") {
  TempDir dir;
  for (const char* n : {"10.obj", "2.obj", "1.OBJ", "notes.txt", "0.objx"}) write_file(dir.file(n), "v 0 0 0\n");
  fs::create_directory(dir.path / "3.obj");  // not a regular file
  const auto frames = list_frames(dir.path.string());
  CHECK(frames == std::vector<std::string>{dir.file("1.OBJ"), dir.file("2.obj"), dir.file("10.obj")});

  SECTION("mixing .obj and .ply is an error") {
    write_file(dir.file("11.ply"), "ply\n");
    const std::string msg = error_of([&] { list_frames(dir.path.string()); });
    CHECK(starts_with(msg, dir.path.string() + ": "));
    CHECK(msg.find("both") != std::string::npos);
  }
  SECTION("a folder without mesh files is an error") {
    fs::create_directory(dir.path / "empty");
    const std::string empty = (dir.path / "empty").string();
    CHECK(starts_with(error_of([&] { list_frames(empty); }), empty + ": "));
  }
  SECTION("a missing input is an error") {
    const std::string missing = dir.file("nope");
    CHECK(starts_with(error_of([&] { list_frames(missing); }), missing + ": "));
  }
}

TEST_CASE("printf pattern: consecutive numbers from 0 or 1", "[meshio]") {
  TempDir dir;
  SECTION("starts at 1 when 0 is missing and stops at the first gap") {
    for (const char* n : {"mesh_0001.obj", "mesh_0002.obj", "mesh_0003.obj", "mesh_0005.obj"})
      write_file(dir.file(n), "");
    const auto frames = list_frames(dir.file("mesh_%04d.obj"));
    CHECK(frames == std::vector<std::string>{dir.file("mesh_0001.obj"), dir.file("mesh_0002.obj"),
                                             dir.file("mesh_0003.obj")});
  }
  SECTION("starts at 0, %d without padding, %% is a literal percent") {
    for (const char* n : {"p%_0.ply", "p%_1.ply", "p%_2.ply", "p%_3.ply"}) write_file(dir.file(n), "");
    const auto frames = list_frames(dir.file("p%%_%d.ply"));
    REQUIRE(frames.size() == 4);
    CHECK(frames.front() == dir.file("p%_0.ply"));
    CHECK(frames.back() == dir.file("p%_3.ply"));
  }
  SECTION("bad patterns and no match are errors starting with the input") {
    write_file(dir.file("a_1.obj"), "");
    for (const std::string& pat : {dir.file("a_%s.obj"), dir.file("a_%d_%d.obj"), dir.file("a_%5d.obj"),
                                   dir.file("a_%"), dir.file("b_%d.obj"), dir.file("a_%%.obj")}) {
      const std::string msg = error_of([&] { list_frames(pat); });
      INFO(msg);
      CHECK(starts_with(msg, pat + ": "));
    }
  }
}

TEST_CASE("OBJ: polygons with more than 3 corners are triangulated as a fan", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("quads.obj");
  write_file(p,
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\n"
             "f 1 2 3 4\n"
             "f 1 2 3 5 4\n"
             "f 3 4 5\n");
  const MeshData m = read_mesh(p);
  CHECK(m.vertex_count() == 5);
  CHECK(m.faces == u32({0, 1, 2, 0, 2, 3, /**/ 0, 1, 2, 0, 2, 4, 0, 4, 3, /**/ 2, 3, 4}));
}

TEST_CASE("OBJ: v/vt/vn corners, negative indices, ignored line types", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("Corners.OBJ");
  write_file(p,
             "# comment\r\n"
             "mtllib x.mtl\r\n"
             "o thing\r\n"
             "g group\r\n"
             "s 1\r\n"
             "usemtl m\r\n"
             "v 1 2 3\r\n"
             "v  4.5e1\t-5 +6 1.0\r\n"   // w component
             "v 7 8 9 0.1 0.2 0.3\r\n"  // colours
             "vt 0.5 0.5\r\n"
             "vn 0 0 1\r\n"
             "f 1/1/1 2/1/1 3/1/1\r\n"
             "f 1//1 2//1 3//1\r\n"
             "f 3/1 2/1 1/1 # trailing comment\r\n"
             "f -3 -2 -1\r\n"
             "f -1/1/1 -2//1 -3/1\r\n"
             "l 1 2\r\n");
  const MeshData m = read_mesh(p);
  REQUIRE(m.vertex_count() == 3);
  CHECK(m.positions == std::vector<double>{1, 2, 3, 45, -5, 6, 7, 8, 9});
  CHECK(m.faces == u32({0, 1, 2, 0, 1, 2, 2, 1, 0, 0, 1, 2, 2, 1, 0}));
}

TEST_CASE("OBJ: write then read round-trips float values exactly", "[meshio]") {
  TempDir dir;
  const std::vector<float> xyz = {0.1f, -0.2f,    1e-7f, 12345.678f, 3.4028235e38f, -1.17549435e-38f,
                                  1.0f / 3, 2.0f / 3, 0.0f,  -0.0f,      1e10f,         7.5f};
  const std::vector<uint32_t> faces = {0, 1, 2, 2, 3, 0};
  const std::string p = dir.file("round.obj");
  write_obj(p, xyz.data(), 4, faces);
  const MeshData m = read_mesh(p);
  REQUIRE(m.positions.size() == xyz.size());
  for (size_t i = 0; i < xyz.size(); ++i) CHECK(static_cast<float>(m.positions[i]) == xyz[i]);
  CHECK(m.faces == faces);

  std::ifstream in(p);
  std::string first;
  std::getline(in, first);
  CHECK(first == "v 0.100000001 -0.200000003 1.00000001e-07");
}

TEST_CASE("PLY: ascii read skips other properties and elements", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("a.ply");
  write_file(p,
             "ply\n"
             "format ascii 1.0\n"
             "comment hello\n"
             "element vertex 4\n"
             "property float nx\n"
             "property float x\n"
             "property double y\n"
             "property list uchar int tags\n"
             "property float z\n"
             "property uchar red\n"
             "element edge 2\n"
             "property list uchar int verts\n"
             "element face 2\n"
             "property list uchar uint vertex_index\n"
             "property int flags\n"
             "end_header\n"
             "9 0 0 0 0 255\n"
             "9 1 0 2 7 7 0 255\n"
             "9 1 1 1 5 0.5 255\n"
             "\n"
             "9 0 1 0 -1 255\n"
             "2 0 1\n"
             "3 1 2 3 extra\n"
             "3 0 1 2 42\n"
             "4 0 1 2 3 43\n");
  const MeshData m = read_mesh(p);
  CHECK(m.positions == std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0.5, 0, 1, -1});
  CHECK(m.faces == u32({0, 1, 2, 0, 1, 2, 0, 2, 3}));
}

namespace {

// 2 "material" elements with a list, 4 vertices with an extra uchar, a triangle and a quad.
std::string little_endian_ply() {
  std::string s =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment made by hand\n"
      "element material 2\n"
      "property list uchar uint ids\n"
      "property short w\n"
      "element vertex 4\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property uchar red\n"
      "element face 2\n"
      "property uchar flags\n"
      "property list uchar int vertex_indices\n"
      "end_header\n";
  s += bytes({0x02, 0x07, 0, 0, 0, 0x08, 0, 0, 0, 0xFF, 0xFF});  // ids {7, 8}, w -1
  s += bytes({0x00, 0x05, 0x00});                                // ids {}, w 5
  s += bytes({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF});        // (0, 0, 0)
  s += bytes({0, 0, 0x80, 0x3F, 0, 0, 0, 0, 0, 0, 0, 0x3F, 1});  // (1, 0, 0.5)
  s += bytes({0, 0, 0, 0, 0, 0, 0, 0x40, 0, 0, 0, 0, 2});        // (0, 2, 0)
  s += bytes({0, 0, 0x80, 0xBF, 0, 0, 0, 0, 0, 0, 0, 0, 3});     // (-1, 0, 0)
  s += bytes({0x09, 0x03, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0});  // flags, {0 1 2}
  s += bytes({0x00, 0x04, 0, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 1, 0, 0, 0});  // {0 2 3 1}
  return s;
}

}  // namespace

TEST_CASE("PLY: binary little-endian read", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("le.PLY");
  write_file(p, little_endian_ply());
  const MeshData m = read_mesh(p);
  CHECK(m.positions == std::vector<double>{0, 0, 0, 1, 0, 0.5, 0, 2, 0, -1, 0, 0});
  CHECK(m.faces == u32({0, 1, 2, 0, 2, 3, 0, 3, 1}));
}

TEST_CASE("PLY: binary big-endian read", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("be.ply");
  std::string s =
      "ply\r\n"
      "format binary_big_endian 1.0\r\n"
      "element vertex 3\r\n"
      "property double x\r\n"
      "property double y\r\n"
      "property double z\r\n"
      "element face 1\r\n"
      "property list ushort uint vertex_index\r\n"
      "property int tag\r\n"
      "end_header\n";
  s += bytes({0x3F, 0xF0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});  // (1, 0, 0)
  s += bytes({0, 0, 0, 0, 0, 0, 0, 0, 0xC0, 0x04, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});  // (0, -2.5, 0)
  s += bytes({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x3F, 0xD0, 0, 0, 0, 0, 0, 0});  // (0, 0, 0.25)
  s += bytes({0x00, 0x03, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0x2A});  // {2 0 1}, tag 42
  write_file(p, s);
  const MeshData m = read_mesh(p);
  CHECK(m.positions == std::vector<double>{1, 0, 0, 0, -2.5, 0, 0, 0, 0.25});
  CHECK(m.faces == u32({2, 0, 1}));
}

TEST_CASE("PLY: write then read round-trips exactly", "[meshio]") {
  TempDir dir;
  const std::vector<float> xyz = {0.1f, -0.2f, 1e-7f, 12345.678f, -3.5f, 1.0f / 3, 0, 1, 2, 3, 4, 5};
  const std::vector<uint32_t> faces = {0, 1, 2, 3, 2, 1, 0, 3, 1};
  const std::string p = dir.file("round.ply");
  write_ply(p, xyz.data(), 4, faces);
  const MeshData m = read_mesh(p);
  REQUIRE(m.positions.size() == xyz.size());
  for (size_t i = 0; i < xyz.size(); ++i) CHECK(m.positions[i] == static_cast<double>(xyz[i]));
  CHECK(m.faces == faces);
}

TEST_CASE("PLY: vertex colours write then read round-trip exactly", "[meshio]") {
  TempDir dir;
  const std::vector<float> xyz = {0.1f, -0.2f, 1e-7f, 12345.678f, -3.5f, 1.0f / 3, 0, 1, 2, 3, 4, 5};
  const std::vector<uint32_t> faces = {0, 1, 2, 3, 2, 1};
  const std::vector<uint8_t> rgb = {255, 0, 0, 0, 128, 255, 1, 2, 3, 254, 253, 252};
  const std::string p = dir.file("colours.ply");
  write_ply(p, xyz.data(), 4, faces, rgb.data());
  const MeshData m = read_mesh(p);
  CHECK(m.colors == rgb);
  REQUIRE(m.positions.size() == xyz.size());
  for (size_t i = 0; i < xyz.size(); ++i) CHECK(m.positions[i] == static_cast<double>(xyz[i]));
  CHECK(m.faces == faces);
  write_ply(p, xyz.data(), 4, faces);
  CHECK(read_mesh(p).colors.empty());  // none written, none read
}

TEST_CASE("PLY: ascii colours as floats scale from 0..1, a partial colour is ignored", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("c.ply");
  write_file(p,
             "ply\nformat ascii 1.0\nelement vertex 2\nproperty float red\nproperty float x\nproperty float y\n"
             "property float z\nproperty float green\nproperty float blue\nend_header\n1 0 0 0 0.5 0\n"
             "0.2 1 1 1 7 -1\n");
  CHECK(read_mesh(p).colors == std::vector<uint8_t>{255, 128, 0, 51, 255, 0});
  write_file(p,
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
             "property uchar red\nend_header\n1 2 3 200\n");
  const MeshData m = read_mesh(p);
  CHECK(m.colors.empty());
  CHECK(m.positions == std::vector<double>{1, 2, 3});
}

TEST_CASE("write: bad faces and unwritable paths throw MeshFileError", "[meshio]") {
  TempDir dir;
  const std::vector<float> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::string bad_dir = dir.file("no/such/dir/x.obj");
  CHECK(starts_with(error_of([&] { write_obj(bad_dir, xyz.data(), 3, {0, 1, 2}); }), bad_dir + ": "));
  CHECK(starts_with(error_of([&] { write_ply(bad_dir, xyz.data(), 3, {0, 1, 2}); }), bad_dir + ": "));
  const std::string p = dir.file("x.ply");
  CHECK(starts_with(error_of([&] { write_ply(p, xyz.data(), 3, {0, 1, 3}); }), p + ": "));
  CHECK(starts_with(error_of([&] { write_obj(p, xyz.data(), 3, {0, 1}); }), p + ": "));
}

TEST_CASE("error: face index past the vertices", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("past.obj");
  write_file(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 9\n");
  check_read_error(p, "line 5: face index 9 is past the 3 vertices");
  write_file(p, "v 0 0 0\nv 1 0 0\nf 1 2 -3\n");
  check_read_error(p, "line 3: relative face index -3");

  const std::string q = dir.file("past.ply");
  write_file(q,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  check_read_error(q, "line 13: face index 3 is past the 3 vertices");
  std::string le = little_endian_ply();
  le[le.size() - 4] = 4;  // last corner of the quad
  write_file(q, le);
  check_read_error(q, "face index 4 is past the 4 vertices");
}

TEST_CASE("error: face index 0 in OBJ", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("zero.obj");
  write_file(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  check_read_error(p, "line 4: face index 0");
}

TEST_CASE("error: face with fewer than 3 corners, empty mesh", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("two.obj");
  write_file(p, "v 0 0 0\nv 1 0 0\nf 1 2\n");
  check_read_error(p, "line 3: face has 2 corners");
  write_file(p, "# nothing\nvt 0 0\n");
  check_read_error(p, "no vertices");
  const std::string q = dir.file("two.ply");
  std::string le = little_endian_ply();
  le[le.size() - 31] = 2;  // corner count of the triangle
  write_file(q, le);
  check_read_error(q, "face 0: face has 2 corners");
}

TEST_CASE("error: NaN coordinate", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("nan.obj");
  write_file(p, "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  check_read_error(p, "line 2: coordinate 'nan' is not finite");
  write_file(p, "v 0 0 0\nv 1 1e999 0\nv 0 1 0\nf 1 2 3\n");
  check_read_error(p, "line 2: coordinate '1e999' is not finite");
  const std::string q = dir.file("nan.ply");
  std::string le = little_endian_ply();
  const size_t v1_y = le.size() - 32 - 4 * 13 + 13 + 4;  // y of vertex 1
  le.replace(v1_y, 4, bytes({0, 0, 0xC0, 0x7F}));
  write_file(q, le);
  check_read_error(q, "vertex 1: coordinate is not finite");
}

TEST_CASE("error: malformed number", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("bad.obj");
  for (const char* text : {"v 1.0 abc 2\n", "v 1.2.3 0 0\n", "v 1 2\n", "v 0 0 0\nf 1 x 1\n", "v 0 0 0\nf 1 1/ 1a\n"}) {
    write_file(p, text);
    const std::string msg = error_of([&] { read_mesh(p); });
    INFO(msg);
    CHECK(starts_with(msg, p + ": line "));
  }
  const std::string q = dir.file("bad.ply");
  write_file(q,
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
             "end_header\n1.0 x 2\n");
  check_read_error(q, "line 8: malformed number 'x'");
  write_file(q, "ply\nformat ascii 1.0\nelement vertex 1e3\nend_header\n");
  check_read_error(q, "line 3: malformed element count");
}

TEST_CASE("error: missing file", "[meshio]") {
  TempDir dir;
  check_read_error(dir.file("missing.obj"), "cannot open");
  check_read_error(dir.file("missing.ply"), "cannot open");
}

TEST_CASE("error: a folder named like a mesh file", "[meshio]") {
  TempDir dir;
  fs::create_directory(dir.file("frame.obj"));
  fs::create_directory(dir.file("frame.ply"));
  check_read_error(dir.file("frame.obj"), "is a folder, not a mesh file");
  check_read_error(dir.file("frame.ply"), "is a folder, not a mesh file");
}

TEST_CASE("error: unknown extension", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("mesh.stl");
  write_file(p, "v 0 0 0\n");
  check_read_error(p, "unknown mesh file extension");
  const std::string q = dir.file("noext");
  write_file(q, "v 0 0 0\n");
  check_read_error(q, "unknown mesh file extension");
}

TEST_CASE("error: truncated binary PLY", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("cut.ply");
  const std::string le = little_endian_ply();
  for (size_t cut : {1u, 5u, 18u, 40u, 60u}) {
    write_file(p, le.substr(0, le.size() - cut));
    check_read_error(p, "truncated");
  }
  write_file(p, le.substr(0, le.find("end_header")));
  check_read_error(p, "no end_header");
}

TEST_CASE("error: PLY header claiming 1e12 vertices in a tiny file", "[meshio]") {
  TempDir dir;
  const std::string p = dir.file("huge.ply");
  for (const char* format : {"binary_little_endian", "ascii"}) {
    write_file(p, std::string("ply\nformat ") + format +
                      " 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n0 0 0 1 1 1\n");
    check_read_error(p, "claims 1000000000000 'vertex' elements");
  }
  write_file(p, "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                "property float z\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n" +
                    std::string(12, '\0') + bytes({0xFF, 0xFF, 0xFF, 0xFF}) + std::string(12, '\0'));
  check_read_error(p, "truncated");
}

TEST_CASE("read_mesh never crashes on arbitrary bytes, it only throws MeshFileError", "[meshio]") {
  TempDir dir;
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf 1 2 3 4\nf -1/2/3 -2//1 -3\n";
  const std::string ply_ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::mt19937 rng(12345);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"f.obj", obj}, {"a.ply", ply_ascii}, {"b.ply", little_endian_ply()}};
  for (const auto& [name, base] : cases) {
    const std::string p = dir.file(name);
    for (int round = 0; round < 300; ++round) {
      std::string s = base;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !s.empty(); ++e) {
        const size_t at = rng() % s.size();
        switch (rng() % 3) {
          case 0: s[at] = static_cast<char>(rng()); break;
          case 1: s.erase(at, 1 + rng() % 8); break;
          default: s.insert(at, 1, "0123456789 -\n/%e."[rng() % 17]); break;
        }
      }
      write_file(p, s);
      try {
        const MeshData m = read_mesh(p);
        for (uint32_t f : m.faces) REQUIRE(f < m.vertex_count());
        for (double v : m.positions) REQUIRE(std::isfinite(v));
      } catch (const MeshFileError& e) {
        REQUIRE(starts_with(e.what(), p + ": "));
      }
    }
  }
}
