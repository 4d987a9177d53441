#pragma once
// A sequence header of a few vertices and faces and up to 300 clusters, for the format tests that
// parse frame chunks against it.
#include <cstdint>

#include "format/sequence_header.h"

namespace ltmc::test {

inline format::SequenceHeader small_header(uint32_t frame_count = 4) {
  format::SequenceHeader h;
  h.vertex_count = 5;
  h.face_count = 3;
  h.frame_count = frame_count;
  h.gop_length = 2;
  h.max_clusters = 300;
  h.key_frame_qp = 14;
  h.matrix_step_log2 = 8;
  h.anchor_step = 1e-4;
  return h;
}

}  // namespace ltmc::test
