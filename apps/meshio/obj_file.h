// Reading OBJ frames (write_obj, the writer, is declared in mesh_file.h). Internal to
// ltmc_meshio: read_mesh is the entry point.
#pragma once

#include <string>

#include "mesh_file.h"

namespace ltmc::meshio::detail {

// The mesh in `data`, the bytes of the OBJ file at `path` (named in errors). Safe on arbitrary
// bytes; throws MeshFileError as read_mesh describes.
MeshData parse_obj(const std::string& path, const std::string& data);

}  // namespace ltmc::meshio::detail
