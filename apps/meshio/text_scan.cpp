#include "text_scan.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>

namespace ltmc::meshio::detail {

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

}  // namespace ltmc::meshio::detail
