// Scanning the text of OBJ and ascii PLY files: spaces, words, numbers, and quoting file bytes in
// error messages. Internal to ltmc_meshio (mesh_file.h does not include it).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ltmc::meshio::detail {

// Quotes the start of `s` for an error message: at most 40 bytes, unprintable ones as '?'.
std::string excerpt(std::string_view s);

// A space within a line; '\n' ends the line, so it is not one.
inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// The first non-space at or after p, or end.
inline const char* skip_spaces(const char* p, const char* end) {
  while (p < end && is_space(*p)) ++p;
  return p;
}

// The first space at or after p, or end.
inline const char* token_end(const char* p, const char* end) {
  while (p < end && !is_space(*p)) ++p;
  return p;
}

// Parses a real number at p. Returns the end of the number, or nullptr if there is none.
const char* parse_real(const char* p, const char* end, double& value);

// Parses an integer at p (an explicit '+' is allowed). Returns its end, or nullptr if there is
// none or it does not fit in int64_t.
const char* parse_int(const char* p, const char* end, int64_t& value);

}  // namespace ltmc::meshio::detail
