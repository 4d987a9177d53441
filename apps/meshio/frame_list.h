// Listing the frame files of a mesh sequence.
#pragma once

#include <string>
#include <vector>

#include "mesh_file.h"  // MeshFileError

namespace ltmc::meshio {

// Natural-order comparison: digit runs compare by numeric value ("2.obj" < "10.obj",
// "mesh_0009" < "mesh_0010"), other characters byte-wise (unsigned). Names that compare equal
// that way (e.g. "01" vs "1") are ordered byte-wise, so the order is total and deterministic.
bool natural_less(const std::string& a, const std::string& b);

// The frames of a sequence. `input` is either
//  - a directory: every regular file directly inside it with extension .obj or .ply
//    (case-insensitive), sorted with natural_less on the file name. It is an error if there are
//    none, or if there are both .obj and .ply files;
//  - or a printf pattern with exactly one %d or %0Nd conversion, e.g. "frames/mesh_%04d.obj";
//    "%%" is a literal percent, any other conversion is an error. The first frame is number 0,
//    or 1 if 0 does not exist; frames continue n+1, n+2, ... until a file is missing.
// An existing directory is always taken as a directory, even if its name contains '%'.
// Returned paths are the directory joined with the file name, or the formatted pattern.
// Throws MeshFileError (message starting with `input`) when nothing matches or `input` doesn't exist.
std::vector<std::string> list_frames(const std::string& input);

}  // namespace ltmc::meshio
