#include "frame_list.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <filesystem>
#include <system_error>

namespace ltmc::meshio {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& input, const std::string& msg) {
  throw MeshFileError(input + ": " + msg);
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// <0, 0, >0 comparing digit runs by value; 0 also for "01" vs "1".
int natural_compare(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (is_digit(a[i]) && is_digit(b[j])) {
      size_t ei = i, ej = j;
      while (ei < a.size() && is_digit(a[ei])) ++ei;
      while (ej < b.size() && is_digit(b[ej])) ++ej;
      while (i < ei && a[i] == '0') ++i;  // leading zeros don't change the value
      while (j < ej && b[j] == '0') ++j;
      if (ei - i != ej - j) return ei - i < ej - j ? -1 : 1;
      const int c = a.compare(i, ei - i, b, j, ej - j);
      if (c != 0) return c;
      i = ei;
      j = ej;
      continue;
    }
    const auto ca = static_cast<unsigned char>(a[i]), cb = static_cast<unsigned char>(b[j]);
    if (ca != cb) return ca < cb ? -1 : 1;
    ++i;
    ++j;
  }
  if (i == a.size() && j == b.size()) return 0;
  return i == a.size() ? -1 : 1;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> list_directory(const std::string& input) {
  std::vector<std::string> obj, ply;
  std::error_code ec;
  for (fs::directory_iterator it(input, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    const std::string ext = lower(it->path().extension().string());
    if (ext == ".obj") obj.push_back(it->path().filename().string());
    else if (ext == ".ply") ply.push_back(it->path().filename().string());
  }
  if (ec) fail(input, "cannot list directory: " + ec.message());
  if (obj.empty() && ply.empty()) fail(input, "directory contains no .obj or .ply files");
  if (!obj.empty() && !ply.empty())
    fail(input, "directory contains both .obj (" + std::to_string(obj.size()) + ") and .ply (" +
                    std::to_string(ply.size()) + ") files; use one format per sequence");
  std::vector<std::string>& names = obj.empty() ? ply : obj;
  std::sort(names.begin(), names.end(), natural_less);
  std::vector<std::string> paths;
  paths.reserve(names.size());
  for (const std::string& n : names) paths.push_back((fs::path(input) / n).string());
  return paths;
}

struct Pattern {
  std::string prefix, suffix;
  size_t width = 0;  // zero-padded width of the number, 0 = none

  std::string format(long long n) const {
    std::string digits = std::to_string(n);
    if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    return prefix + digits + suffix;
  }
};

Pattern parse_pattern(const std::string& input) {
  Pattern pat;
  int conversions = 0;
  for (size_t i = 0; i < input.size(); ++i) {
    std::string& out = conversions == 0 ? pat.prefix : pat.suffix;
    if (input[i] != '%') {
      out += input[i];
      continue;
    }
    if (i + 1 < input.size() && input[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    // %d or %0Nd
    size_t j = i + 1;
    size_t width = 0;
    if (j < input.size() && input[j] == '0') {
      ++j;
      while (j < input.size() && is_digit(input[j])) {
        width = width * 10 + static_cast<size_t>(input[j] - '0');
        if (width > 64) fail(input, "zero-padded width in the pattern is too large");
        ++j;
      }
    }
    if (j >= input.size() || input[j] != 'd')
      fail(input, "unsupported conversion in frame pattern (only %d, %0Nd and %% are allowed)");
    if (++conversions > 1) fail(input, "frame pattern has more than one %d conversion");
    pat.width = width;
    i = j;
  }
  if (conversions == 0) fail(input, "frame pattern has no %d conversion");
  return pat;
}

bool file_exists(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::vector<std::string> list_pattern(const std::string& input) {
  const Pattern pat = parse_pattern(input);
  long long n = 0;
  if (!file_exists(pat.format(0))) {
    n = 1;
    if (!file_exists(pat.format(1)))
      fail(input, "no frame files found (tried '" + pat.format(0) + "' and '" + pat.format(1) + "')");
  }
  std::vector<std::string> paths;
  for (; n <= INT_MAX; ++n) {  // INT_MAX: %d range
    std::string p = pat.format(n);
    if (!file_exists(p)) break;
    paths.push_back(std::move(p));
  }
  return paths;
}

}  // namespace

bool natural_less(const std::string& a, const std::string& b) {
  const int c = natural_compare(a, b);
  return c != 0 ? c < 0 : a < b;
}

std::vector<std::string> list_frames(const std::string& input) {
  if (input.empty()) fail(input, "empty frame input (expected a directory or a %d pattern)");
  std::error_code ec;
  if (fs::is_directory(input, ec)) return list_directory(input);
  if (input.find('%') != std::string::npos) return list_pattern(input);
  if (fs::exists(input, ec)) fail(input, "is neither a directory nor a frame pattern with %d");
  fail(input, "no such directory (expected a directory or a %d pattern)");
}

}  // namespace ltmc::meshio
