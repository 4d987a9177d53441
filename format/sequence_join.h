#pragma once
// Joining .ltmc files into one, chunk by chunk, without re-encoding: the pieces that
// `ltmc-enc --frames A:B` writes become the whole sequence again (ltmc-cat).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "format/key_frame_chunk.h"
#include "format/sequence_header.h"

namespace ltmc::format {

// One input file: its bytes (not owned) and the name that error messages give it.
struct JoinPiece {
  std::string name;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

struct JoinSummary {
  uint32_t frame_count = 0;
  uint32_t key_frames = 0;
  uint32_t vertex_maps_left_out = 0;  // key-frame vertex maps equal to the one already in force
  uint32_t segments = 0;              // 1 for a file of one topology
};

// Writes to `out` one .ltmc file holding the frames of `pieces`, in order, one after another.
// Every piece must be a whole file of the first piece's frame rate and matrix step. Where a
// piece's mesh (its vertex count, faces, texture coordinates or anchor step) is the one in force,
// the joined file goes on with it; where it differs, the joined file starts a segment (format
// 1.8, spec §3.2c): a SEGM, then the piece's TEXC and CONN or CONK as they were. Pieces that are
// segmented themselves bring their segments. The joined file keeps the first piece's SEQH (with
// the summed frame count, the largest cluster count, and the segmented flag where it has a
// segment), TEXC and CONN (or CONK); each KEYF and INTF is copied with its frame index moved on by
// the frames before it and a new CRC; the seek index is written anew, then FEND.
// A GOP boundary falls at every join (spec §2 allows a key frame at any frame). A piece's first
// key frame must carry a vertex map; where it equals the map already in force, it is left out,
// as the encoder itself does. Unknown ancillary chunks and old seek indexes are dropped, since
// their contents cannot be renumbered.
//
// Decoding the result gives exactly the frames of decoding the pieces one after another: each
// KEYF resets all decoder state but the vertex map, and each SEGM that too. Safe on untrusted input: each piece's chunks
// and fields are checked as a decoder would (CRCs, order, frame indices, counts, limits; not the
// Draco meshes or the reconstructions). False with `error` naming the piece at fault; `out` is
// then unspecified.
//
// A piece whose faces come from its first key frame (CONK, format 1.2) needs `key_frames.faces`,
// which gives them from that KEYF (the codec's Draco decode; this layer has none). The joined file
// keeps the first piece's CONN or CONK.
//
// Texture coordinates (TEXC, format 1.5) are part of the mesh: a piece whose corners take other
// coordinates than the segment in force's (or has them where it has none) starts a segment.
//
// A vertex map coded by neighbours (format 1.6) needs the Draco faces too: with
// `key_frames.vertex_map`, it is formed and left out where it equals the map in force, as a map of
// values or deltas is; without, it is kept.
using KeyFrameFaces = std::function<bool(const KeyFrameChunk& key, const std::vector<uint32_t>& point_vertices,
                                         uint32_t face_count, std::vector<uint32_t>& faces, std::string& error)>;
using KeyFrameVertexMap = std::function<bool(const KeyFrameChunk& key, uint32_t face_count,
                                             std::vector<uint32_t>& vertex_map, std::string& error)>;
struct KeyFrameDecoding {
  KeyFrameFaces faces;
  KeyFrameVertexMap vertex_map;
};
bool join_sequences(const std::vector<JoinPiece>& pieces, std::vector<uint8_t>& out, JoinSummary& summary,
                    std::string& error, const KeyFrameDecoding& key_frames = {}, const DecodeLimits& limits = {});

}  // namespace ltmc::format
