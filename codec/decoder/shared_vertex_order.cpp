#include "codec/decoder/shared_vertex_order.h"

#include "codec/common/vertex_order.h"

namespace ltmc {

const std::vector<uint32_t>& SharedVertexOrder::get() {
  std::call_once(computed_, [this] { order_ = fill_reducing_vertex_order(faces_, vertex_count_); });
  return order_;
}

}  // namespace ltmc
