// Reading PLY frames (write_ply, the writer, is declared in mesh_file.h). Internal to
// ltmc_meshio: read_mesh is the entry point.
#pragma once

#include <string>

#include "mesh_file.h"

namespace ltmc::meshio::detail {

// The mesh in `data`, the bytes of the PLY file at `path` (named in errors): ascii or binary,
// either byte order. Safe on arbitrary bytes; element counts are checked against the size of
// `data` before anything is allocated. Throws MeshFileError as read_mesh describes.
MeshData parse_ply(const std::string& path, const std::string& data);

}  // namespace ltmc::meshio::detail
