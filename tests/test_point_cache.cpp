#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "point_cache.h"
#include "temp_dir.h"

using namespace ltmc::meshio;
namespace fs = std::filesystem;
using ltmc::test::TempDir;
using ltmc::test::write_file;

namespace {

std::string get_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// 32-bit words spelled out byte by byte in the stated order.
std::string le32(uint32_t v) {
  return {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
          static_cast<char>((v >> 16) & 0xff), static_cast<char>((v >> 24) & 0xff)};
}
std::string be32(uint32_t v) {
  return {static_cast<char>((v >> 24) & 0xff), static_cast<char>((v >> 16) & 0xff),
          static_cast<char>((v >> 8) & 0xff), static_cast<char>(v & 0xff)};
}

// IEEE 754 single-precision bit patterns of a few exact values.
struct F32 {
  uint32_t bits;
  double value;
};
constexpr F32 kZero{0x00000000, 0.0}, kOne{0x3F800000, 1.0}, kTwo{0x40000000, 2.0},
    kThree{0x40400000, 3.0}, kFour{0x40800000, 4.0}, kMinusOne{0xBF800000, -1.0},
    kHalf{0x3F000000, 0.5}, kQuarter{0x3E800000, 0.25}, kOneAndHalf{0x3FC00000, 1.5},
    kMinusTwoAndHalf{0xC0200000, -2.5}, kHundred{0x42C80000, 100.0}, kTen{0x41200000, 10.0};
constexpr uint32_t kNaN = 0x7FC00000, kPlusInf = 0x7F800000;

// Two frames of three vertices.
const std::vector<F32> kFrame0 = {kZero, kOne, kTwo, kThree, kFour, kMinusOne, kHalf, kQuarter, kOneAndHalf};
const std::vector<F32> kFrame1 = {kMinusTwoAndHalf, kHundred, kTen, kOne, kZero, kHalf,
                                  kTwo, kMinusOne, kQuarter};

std::vector<double> values(const std::vector<F32>& f) {
  std::vector<double> v;
  for (const F32& x : f) v.push_back(x.value);
  return v;
}

std::string frame_bytes(const std::vector<F32>& f, bool big_endian) {
  std::string s;
  for (const F32& x : f) s += big_endian ? be32(x.bits) : le32(x.bits);
  return s;
}

std::string pc2_header(uint32_t version, uint32_t verts, uint32_t start_bits, uint32_t sampling_bits,
                       uint32_t frames) {
  std::string s = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};
  return s + le32(version) + le32(verts) + le32(start_bits) + le32(sampling_bits) + le32(frames);
}

std::string mdd_header(uint32_t frames, uint32_t verts, const std::vector<uint32_t>& time_bits) {
  std::string s = be32(frames) + be32(verts);
  for (uint32_t t : time_bits) s += be32(t);
  return s;
}

// 1/24 s and 2/24 s as float32.
constexpr uint32_t kT0 = 0x00000000, kT1 = 0x3D2AAAAB, kT2 = 0x3DAAAAAB;

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

template <class F>
std::string cache_error_of(F&& f) {
  try {
    f();
  } catch (const MeshFileError& e) {
    return e.what();
  }
  return "<no MeshFileError thrown>";
}

// Opening `path` must throw a one-line MeshFileError that starts with the path.
void check_open_error(const std::string& path, const std::string& expected_part) {
  const std::string msg = cache_error_of([&] { PointCacheReader r(path); });
  INFO(msg);
  CHECK(starts_with(msg, path + ": "));
  CHECK(msg.find('\n') == std::string::npos);
  CHECK(msg.find(expected_part) != std::string::npos);
}

std::vector<float> random_frame(std::mt19937& rng, size_t vertices) {
  std::uniform_real_distribution<float> d(-1000.0f, 1000.0f);
  std::vector<float> f(3 * vertices);
  for (float& x : f) x = d(rng);
  f[0] = std::numeric_limits<float>::denorm_min();
  f[1] = -0.0f;
  f[2] = std::numeric_limits<float>::max();
  return f;
}

}  // namespace

TEST_CASE("point cache: PC2 written byte by byte from the layout reads back exactly", "[point_cache]") {
  TempDir dir;
  const std::string path = dir.file("hand.pc2");
  // start frame 10, sampling 0.5
  write_file(path, pc2_header(1, 3, kTen.bits, kHalf.bits, 2) + frame_bytes(kFrame0, false) +
                     frame_bytes(kFrame1, false));
  REQUIRE(get_file(path).size() == 32 + 12 * 3 * 2);

  PointCacheReader r(path);
  CHECK(r.info().vertex_count == 3);
  CHECK(r.info().frame_count == 2);
  CHECK(r.info().start_frame == 10.0f);
  CHECK(r.info().sampling == 0.5f);
  CHECK(r.info().frames_per_second == 0.0f);
  CHECK_FALSE(r.info().had_rest_frame);
  CHECK(r.read_frame(1) == values(kFrame1));  // any order
  CHECK(r.read_frame(0) == values(kFrame0));
  std::vector<double> reused(100, 7.0);
  r.read_frame(1, reused);
  CHECK(reused == values(kFrame1));

  const std::string msg = cache_error_of([&] { r.read_frame(2); });
  CHECK(starts_with(msg, path + ": "));
}

TEST_CASE("point cache: MDD written byte by byte (big-endian) reads back exactly", "[point_cache]") {
  TempDir dir;
  const std::string path = dir.file("hand.MDD");  // extension case-insensitive
  write_file(path, mdd_header(2, 3, {kT0, kT1}) + frame_bytes(kFrame0, true) + frame_bytes(kFrame1, true));
  REQUIRE(get_file(path).size() == 8 + 4 * 2 + 12 * 3 * 2);

  PointCacheReader r(path);
  CHECK(r.info().vertex_count == 3);
  CHECK(r.info().frame_count == 2);
  CHECK_FALSE(r.info().had_rest_frame);
  CHECK(r.info().frames_per_second == Approx(24.0f).epsilon(1e-6));
  CHECK(r.read_frame(0) == values(kFrame0));
  CHECK(r.read_frame(1) == values(kFrame1));
}

TEST_CASE("point cache: MDD frames per second is 0 unless the times increase", "[point_cache]") {
  TempDir dir;
  const std::string one = dir.file("one.mdd"), flat = dir.file("flat.mdd"), nan = dir.file("nan.mdd");
  write_file(one, mdd_header(1, 3, {kT0}) + frame_bytes(kFrame0, true));
  write_file(flat, mdd_header(2, 3, {kT1, kT1}) + frame_bytes(kFrame0, true) + frame_bytes(kFrame1, true));
  write_file(nan, mdd_header(2, 3, {kT0, kNaN}) + frame_bytes(kFrame0, true) + frame_bytes(kFrame1, true));
  CHECK(PointCacheReader(one).info().frames_per_second == 0.0f);
  CHECK(PointCacheReader(flat).info().frames_per_second == 0.0f);
  CHECK(PointCacheReader(nan).info().frames_per_second == 0.0f);
}

TEST_CASE("point cache: MDD holding F+1 frames skips the rest frame and says so", "[point_cache]") {
  TempDir dir;
  const std::string path = dir.file("blender.mdd");
  // Header counts 2 frames; the file holds a rest frame (frame 1's data reversed) plus 2 frames.
  std::vector<F32> rest(kFrame1.rbegin(), kFrame1.rend());
  write_file(path, mdd_header(2, 3, {kT0, kT1}) + frame_bytes(rest, true) + frame_bytes(kFrame0, true) +
                     frame_bytes(kFrame1, true));

  PointCacheReader r(path);
  CHECK(r.info().frame_count == 2);
  CHECK(r.info().had_rest_frame);
  CHECK(r.read_frame(0) == values(kFrame0));
  CHECK(r.read_frame(1) == values(kFrame1));
  CHECK(starts_with(cache_error_of([&] { r.read_frame(2); }), path + ": "));
}

TEST_CASE("point cache: PC2 writer and reader round-trip float-exactly", "[point_cache]") {
  TempDir dir;
  const std::string path = dir.file("round.Pc2");
  std::mt19937 rng(7);
  const size_t V = 5000;  // more than one read chunk
  std::vector<std::vector<float>> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(random_frame(rng, V));

  PointCacheWriter w(path, V, 4, 30.0f);
  for (const auto& f : frames) w.write_frame(f.data());
  w.finish();
  REQUIRE(get_file(path).size() == 32 + 12 * V * 4);

  PointCacheReader r(path);
  CHECK(r.info().vertex_count == V);
  CHECK(r.info().frame_count == 4);
  CHECK(r.info().start_frame == 0.0f);
  CHECK(r.info().sampling == 1.0f);
  for (uint32_t i = 0; i < 4; ++i) {
    const std::vector<double> got = r.read_frame(3 - i);
    REQUIRE(got.size() == 3 * V);
    const std::vector<double> want(frames[3 - i].begin(), frames[3 - i].end());
    CHECK(got == want);
    CHECK(std::signbit(got[1]));  // -0.0 survives
  }
}

TEST_CASE("point cache: MDD writer and reader round-trip float-exactly", "[point_cache]") {
  TempDir dir;
  const std::string path = dir.file("round.mdd");
  std::mt19937 rng(11);
  const size_t V = 4097;
  std::vector<std::vector<float>> frames;
  for (int i = 0; i < 3; ++i) frames.push_back(random_frame(rng, V));

  PointCacheWriter w(path, V, 3, 24.0f);
  for (const auto& f : frames) w.write_frame(f.data());
  w.finish();
  const std::string bytes = get_file(path);
  REQUIRE(bytes.size() == 8 + 4 * 3 + 12 * V * 3);  // exactly F frames, no rest frame
  CHECK(bytes.substr(0, 20) == mdd_header(3, V, {kT0, kT1, kT2}));  // big-endian, t_i = i / fps

  PointCacheReader r(path);
  CHECK(r.info().vertex_count == V);
  CHECK(r.info().frame_count == 3);
  CHECK_FALSE(r.info().had_rest_frame);
  CHECK(r.info().frames_per_second == Approx(24.0f).epsilon(1e-6));
  for (uint32_t i = 0; i < 3; ++i) {
    const std::vector<double> want(frames[i].begin(), frames[i].end());
    CHECK(r.read_frame(i) == want);
  }
}

TEST_CASE("point cache: writer checks the frame count, coordinates and arguments", "[point_cache]") {
  TempDir dir;
  const std::vector<float> f = {1, 2, 3, 4, 5, 6};

  SECTION("finish with fewer frames than announced throws") {
    const std::string path = dir.file("short.pc2");
    PointCacheWriter w(path, 2, 3, 24);
    w.write_frame(f.data());
    CHECK(starts_with(cache_error_of([&] { w.finish(); }), path + ": "));
  }
  SECTION("a frame beyond the announced count throws") {
    const std::string path = dir.file("long.mdd");
    PointCacheWriter w(path, 2, 1, 24);
    w.write_frame(f.data());
    CHECK(starts_with(cache_error_of([&] { w.write_frame(f.data()); }), path + ": "));
    w.finish();
    CHECK(PointCacheReader(path).read_frame(0) == std::vector<double>(f.begin(), f.end()));
  }
  SECTION("a non-finite coordinate throws") {
    const std::string path = dir.file("nan.pc2");
    PointCacheWriter w(path, 2, 1, 24);
    std::vector<float> bad = f;
    bad[4] = std::numeric_limits<float>::infinity();
    CHECK(starts_with(cache_error_of([&] { w.write_frame(bad.data()); }), path + ": "));
  }
  SECTION("bad arguments throw") {
    const std::string mdd = dir.file("x.mdd"), obj = dir.file("x.obj"), pc2 = dir.file("x.pc2");
    CHECK(starts_with(cache_error_of([&] { PointCacheWriter(mdd, 2, 1, 0.0f); }), mdd + ": "));
    CHECK(starts_with(cache_error_of([&] { PointCacheWriter(obj, 2, 1, 24); }), obj + ": "));
    CHECK(starts_with(cache_error_of([&] { PointCacheWriter(pc2, 0, 1, 24); }), pc2 + ": "));
    CHECK(starts_with(cache_error_of([&] { PointCacheWriter(pc2, 2, 0, 24); }), pc2 + ": "));
    CHECK(starts_with(cache_error_of([&] { PointCacheWriter(pc2, 1u << 31, 1, 24); }), pc2 + ": "));
    PointCacheWriter w(pc2, 2, 1, 0.0f);  // PC2 does not use the rate
    w.write_frame(f.data());
    w.finish();
    CHECK(PointCacheReader(pc2).info().sampling == 1.0f);
  }
}

TEST_CASE("point cache: is_point_cache_path accepts .pc2 and .mdd in any case", "[point_cache]") {
  CHECK(is_point_cache_path("a/b.pc2"));
  CHECK(is_point_cache_path("B.PC2"));
  CHECK(is_point_cache_path("x.Mdd"));
  CHECK_FALSE(is_point_cache_path("x.obj"));
  CHECK_FALSE(is_point_cache_path("pc2"));
  CHECK_FALSE(is_point_cache_path("x.pc2.gz"));
  TempDir dir;
  write_file(dir.file("cache.obj"), "v 0 0 0\n");
  check_open_error(dir.file("cache.obj"), "extension");
}

TEST_CASE("point cache: wrong PC2 magic throws MeshFileError starting with the path", "[point_cache]") {
  TempDir dir;
  const std::string path = dir.file("magic.pc2");
  std::string bytes = pc2_header(1, 3, kZero.bits, kOne.bits, 1) + frame_bytes(kFrame0, false);
  bytes[10] = '3';  // POINTCACHE3
  write_file(path, bytes);
  check_open_error(path, "POINTCACHE2");
  bytes[10] = '2';
  bytes[11] = ' ';  // missing terminating NUL
  write_file(path, bytes);
  check_open_error(path, "POINTCACHE2");
}

TEST_CASE("point cache: wrong PC2 version throws MeshFileError starting with the path", "[point_cache]") {
  TempDir dir;
  const std::string path = dir.file("version.pc2");
  write_file(path, pc2_header(2, 3, kZero.bits, kOne.bits, 1) + frame_bytes(kFrame0, false));
  check_open_error(path, "version 2");
}

TEST_CASE("point cache: truncated file throws MeshFileError starting with the path", "[point_cache]") {
  TempDir dir;
  const std::string full_pc2 =
      pc2_header(1, 3, kZero.bits, kOne.bits, 2) + frame_bytes(kFrame0, false) + frame_bytes(kFrame1, false);
  const std::string full_mdd =
      mdd_header(2, 3, {kT0, kT1}) + frame_bytes(kFrame0, true) + frame_bytes(kFrame1, true);
  const std::string pc2 = dir.file("cut.pc2"), mdd = dir.file("cut.mdd");

  write_file(pc2, "");
  check_open_error(pc2, "truncated");
  write_file(pc2, full_pc2.substr(0, 31));  // inside the header
  check_open_error(pc2, "truncated");
  write_file(pc2, full_pc2.substr(0, 32 + 36));  // a whole frame missing
  check_open_error(pc2, "truncated");
  write_file(pc2, full_pc2.substr(0, full_pc2.size() - 1));  // inside the last frame
  check_open_error(pc2, "fits no frame count");

  write_file(mdd, full_mdd.substr(0, 7));
  check_open_error(mdd, "truncated");
  write_file(mdd, full_mdd.substr(0, 10));  // inside the frame times
  check_open_error(mdd, "truncated");
  write_file(mdd, full_mdd.substr(0, 16 + 36));  // a whole frame missing
  check_open_error(mdd, "truncated");

  const std::string missing = dir.file("missing.pc2");
  check_open_error(missing, "cannot open");
  fs::create_directory(dir.path / "dir.mdd");
  check_open_error(dir.file("dir.mdd"), "");
}

TEST_CASE("point cache: file size that fits no frame count throws MeshFileError starting with the path",
          "[point_cache]") {
  TempDir dir;
  const std::string pc2 = dir.file("odd.pc2"), mdd = dir.file("odd.mdd");
  write_file(pc2, pc2_header(1, 3, kZero.bits, kOne.bits, 1) + frame_bytes(kFrame0, false) + "\x01\x02\x03\x04");
  check_open_error(pc2, "fits no frame count");
  // One frame more than the header says: only MDD allows an extra (rest) frame.
  write_file(pc2, pc2_header(1, 3, kZero.bits, kOne.bits, 1) + frame_bytes(kFrame0, false) +
                    frame_bytes(kFrame1, false));
  check_open_error(pc2, "header says 1 frame");

  write_file(mdd, mdd_header(1, 3, {kT0}) + frame_bytes(kFrame0, true) + "\x01\x02");
  check_open_error(mdd, "fits no frame count");
  // F + 2 frames.
  write_file(mdd, mdd_header(1, 3, {kT0}) + frame_bytes(kFrame0, true) + frame_bytes(kFrame1, true) +
                    frame_bytes(kFrame0, true));
  check_open_error(mdd, "header says 1 frame");
}

TEST_CASE("point cache: header claiming 2^31 vertices in a tiny file throws MeshFileError starting with the path",
          "[point_cache]") {
  TempDir dir;
  const std::string pc2 = dir.file("huge.pc2"), mdd = dir.file("huge.mdd");
  const std::string frame = frame_bytes(kFrame0, false);

  write_file(pc2, pc2_header(1, 0x80000000u, kZero.bits, kOne.bits, 1) + frame);  // 2^31 (negative int32)
  check_open_error(pc2, "vertex count");
  write_file(pc2, pc2_header(1, 0x7FFFFFFFu, kZero.bits, kOne.bits, 0x7FFFFFFFu) + frame);  // 12·V·F > 2^64
  check_open_error(pc2, "fits no frame count");
  write_file(pc2, pc2_header(1, 0x7FFFFFFFu, kZero.bits, kOne.bits, 1));  // header only
  check_open_error(pc2, "truncated");
  write_file(pc2, pc2_header(1, 0, kZero.bits, kOne.bits, 1));
  check_open_error(pc2, "no vertices");

  write_file(mdd, mdd_header(1, 0x80000000u, {kT0}) + frame);
  check_open_error(mdd, "vertex count");
  write_file(mdd, mdd_header(0x7FFFFFFFu, 0x7FFFFFFFu, {kT0}) + frame);  // times alone exceed the file
  check_open_error(mdd, "frame times");
  write_file(mdd, mdd_header(0x80000000u, 3, {kT0}) + frame);
  check_open_error(mdd, "frame count");
}

TEST_CASE("point cache: NaN coordinate throws when that frame is read", "[point_cache]") {
  TempDir dir;
  for (const bool big : {false, true}) {
    const std::string path = dir.file(big ? "nan.mdd" : "nan.pc2");
    std::string f1 = frame_bytes(kFrame1, big);
    const std::string nan = big ? be32(kNaN) : le32(kNaN);
    f1.replace(4 * 4, 4, nan);  // vertex 1, y
    std::string f2 = frame_bytes(kFrame0, big);
    f2.replace(4 * 8, 4, big ? be32(kPlusInf) : le32(kPlusInf));  // vertex 2, z
    const std::string body = frame_bytes(kFrame0, big) + f1 + f2;
    write_file(path, (big ? mdd_header(3, 3, {kT0, kT1, kT2}) : pc2_header(1, 3, kZero.bits, kOne.bits, 3)) + body);

    PointCacheReader r(path);  // opening does not read the frames
    CHECK(r.read_frame(0) == values(kFrame0));
    const std::string msg = cache_error_of([&] { r.read_frame(1); });
    INFO(msg);
    CHECK(starts_with(msg, path + ": "));
    CHECK(msg.find("frame 1, vertex 1") != std::string::npos);
    CHECK(starts_with(cache_error_of([&] { r.read_frame(2); }), path + ": "));
    CHECK(r.read_frame(0) == values(kFrame0));  // the reader is still usable
  }
}
