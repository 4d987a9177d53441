#pragma once
// The faces' fill-reducing vertex order (codec/common/vertex_order.h), which every key frame's
// system after the first GOP is factored in: computed once per decoder, by whichever of its
// threads first needs it (the decoder, or the one preparing the next GOP), and then shared.
#include <cstdint>
#include <mutex>
#include <vector>

namespace ltmc {

class SharedVertexOrder {
 public:
  // `faces` must outlive this object.
  SharedVertexOrder(const std::vector<uint32_t>& faces, uint32_t vertex_count)
      : faces_(faces), vertex_count_(vertex_count) {}
  // The order, computed at the first call (the other threads wait for it); empty for meshes the
  // library orders itself.
  const std::vector<uint32_t>& get();

 private:
  const std::vector<uint32_t>& faces_;
  uint32_t vertex_count_;
  std::once_flag computed_;
  std::vector<uint32_t> order_;
};

}  // namespace ltmc
