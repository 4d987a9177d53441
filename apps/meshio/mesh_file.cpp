// read_mesh: the extension chooses the format. The readers and writers are one file per format
// (obj_file.cpp, ply_file.cpp) over what they share (mesh_file_common.h, text_scan.h).
#include "mesh_file.h"

#include <cctype>
#include <filesystem>

#include "mesh_file_common.h"
#include "obj_file.h"
#include "ply_file.h"
#include "text_scan.h"

namespace ltmc::meshio {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

using detail::excerpt;
using detail::fail;
using detail::parse_obj;
using detail::parse_ply;
using detail::read_whole_file;

MeshData read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply")
    fail(path, "unknown mesh file extension " + excerpt(ext) + " (expected .obj or .ply)");
  const std::string data = read_whole_file(path);
  if (ext == ".obj") return parse_obj(path, data);
  return parse_ply(path, data);
}

}  // namespace ltmc::meshio
