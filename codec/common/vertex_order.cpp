#include "codec/common/vertex_order.h"

namespace ltmc {

std::vector<uint32_t> fill_reducing_vertex_order(const std::vector<uint32_t>& faces, uint32_t vertex_count) {
#if LTMC_USE_CHOLMOD
  if (vertex_count >= kNestedDissectionVertices) return cholmod_vertex_order(faces, vertex_count);
#endif
  (void)faces, (void)vertex_count;
  return {};
}

}  // namespace ltmc
