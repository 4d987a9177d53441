#pragma once
// What the tools share: reading a sequence of mesh files, writing outputs so that a failed run
// leaves nothing behind, and the one-line error convention.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "codec/encoder/sequence_encoder.h"

namespace ltmc::meshio {
class PointCacheReader;
}

namespace ltmc::app {

// A mesh sequence on disk: one file per frame (OBJ/PLY), or a point cache (PC2/MDD) whose faces
// come from a rest mesh; and the connectivity.
struct MeshSequence {
  std::vector<std::string> files;                   // per frame; for a point cache, the cache once
  std::shared_ptr<meshio::PointCacheReader> cache;  // set for PC2/MDD input
  std::vector<uint32_t> faces;
  uint32_t vertex_count = 0;
  uint32_t frame_count = 0;
  float frames_per_second = 0;  // from an MDD's frame times, else 0 (unknown)
  // The first frame's (or the rest mesh's) texture coordinates, 2 per corner of `faces`; empty if
  // none. With texture_coordinates_checked, every later frame that has any must carry the same.
  std::vector<double> corner_uvs;
  bool texture_coordinates_checked = true;
  // A folder of frames whose topology changes (find_segments): runs of frames over one mesh, the
  // first one's being `faces`, `vertex_count` and `corner_uvs` above. Empty until found.
  struct Segment {
    uint32_t first_frame = 0;
    uint32_t vertex_count = 0;
    std::vector<uint32_t> faces;
    std::vector<double> corner_uvs;
    // The earliest frame of the input with this mesh, whose geometry gives a piece's anchor step
    // (every piece of a segment finds the same one).
    uint32_t anchor_frame = 0;
  };
  std::vector<Segment> segments;
};

// Lists the frames (folder or printf pattern) and reads the first, or opens a .pc2/.mdd with the
// faces of `rest_mesh` (required for point caches, which store none). Throws std::runtime_error.
MeshSequence open_mesh_sequence(const std::string& input, const std::string& rest_mesh = {});
// Reads the frame files first..last of the sequence and starts a segment wherever the vertex
// count, the faces or (with texture_coordinates_checked) the texture coordinates differ from the
// frame before's; with `uvs` false the texture coordinates are left out. The first segment is
// frame first's, whose anchor frame is found from frame 0 on, and whose start is given as `first`.
// A point cache is one segment. Throws std::runtime_error naming the file at fault.
void find_segments(MeshSequence& sequence, bool uvs, uint32_t first, uint32_t last);
// A FrameSource over the files that checks each frame against the first one's connectivity (and
// texture coordinates, unless the sequence says not to), or its segment's once they are found.
FrameSource mesh_frame_source(const MeshSequence& sequence);

// Frames first..last (inclusive, 0-based) of a sequence: what ltmc-enc --frames A:B encodes.
struct FrameRange {
  uint32_t first = 0, last = 0;
  uint32_t count() const { return last - first + 1; }
};
// Parses "A:B" (A <= B < frame_count). Throws std::runtime_error with a one-line message naming
// the bad range.
FrameRange parse_frame_range(const std::string& text, uint32_t frame_count);

// Parses ltmc-enc's --target: "kg=P", "normal=D", "vertex=E" or "bpvf=B" with a positive finite
// value. Empty on success, else a one-line message.
std::string parse_target(const std::string& text, EncoderTarget& target);

// Writes `bytes` to `path` through a temporary file in the same folder, renamed into place at the
// end, so a reader never sees half a file. Throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes);
std::vector<uint8_t> read_whole_file(const std::string& path);

// Keeps a temporary file or folder and removes it unless commit() is called (failed runs leave nothing).
class PendingOutput {
 public:
  explicit PendingOutput(std::string final_path);
  ~PendingOutput();
  const std::string& temporary_path() const { return temporary_; }
  void commit(bool replace_existing);  // rename into place; throws std::runtime_error

 private:
  std::string final_, temporary_;
  bool committed_ = false;
};

}  // namespace ltmc::app
