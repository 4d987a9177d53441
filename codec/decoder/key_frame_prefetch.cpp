#include "codec/decoder/key_frame_prefetch.h"

#include <cstring>

#include "codec/common/key_frame_decoding.h"

namespace ltmc {

bool prepare_key_frame(format::KeyFrameChunk& key, const format::SequenceHeader& header,
                       const std::vector<uint32_t>& faces, std::vector<uint32_t>& vertex_map,
                       std::vector<double>& key_positions, ReconstructionSystem* system, std::string& error,
                       SharedVertexOrder* vertex_order) {
  if (key.has_vertex_map && !key.vertex_map_by_neighbours)
    vertex_map = std::move(key.vertex_map);
  else if (!key.has_vertex_map && vertex_map.empty())
    return error = "the first key frame has no vertex map", false;
  if (!decode_key_frame(key.draco_mesh.data(), key.draco_mesh.size(), header.face_count,
                        key.vertex_map_by_neighbours ? &key.vertex_map_code : nullptr, vertex_map,
                        key.loose_positions, key_positions, error))
    return false;
  if (!system) return true;
  std::vector<uint8_t> face_used(header.face_count, 1);
  for (uint32_t j : key.skipped_faces) face_used[j] = 0;
  if (!system->build(key_positions, faces, face_used, key.anchors)) return error = system->error(), false;
  // Never the file's first GOP (GopDecoder::vertex_order says why).
  if (vertex_order && key.frame_index > 0) system->order_by(vertex_order->get());
  if (!system->factor())
    return error = system->error(), false;
  return true;
}

KeyFramePrefetch::~KeyFramePrefetch() {
  retire_current();
  for (auto& task : retired_) task->thread.join();
}

void KeyFramePrefetch::retire_current() {
  if (current_) retired_.push_back(std::move(current_));
}

void KeyFramePrefetch::start(uint64_t offset, std::vector<uint8_t> payload, const format::SequenceHeader& bounds,
                             const format::DecodeLimits& limits, const std::vector<uint32_t>& faces,
                             const std::vector<uint32_t>& vertex_map,
                             std::shared_ptr<SharedVertexOrder> vertex_order) {
  retire_current();
  // Threads left behind by seeks are joined once they have finished, so that they do not pile up.
  for (size_t i = 0; i < retired_.size();) {
    if (retired_[i]->done) {
      retired_[i]->thread.join();
      retired_.erase(retired_.begin() + long(i));
    } else {
      ++i;
    }
  }
  auto task = std::make_unique<Task>();
  task->offset = offset;
  task->payload = std::move(payload);
  Task* t = task.get();
  // The thread reads only its task, copies of the header and limits, and the decoder's faces,
  // which no one writes after open. The decoder reads the task only after joining the thread.
  t->thread = std::thread([t, bounds, limits, &faces, map = vertex_map, order = std::move(vertex_order)]() mutable {
    try {
      format::KeyFrameChunk key;
      std::string message;
      format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
      auto result = std::make_unique<PreparedKeyFrame>();
      result->vertex_map = std::move(map);
      if (format::parse(t->payload, bounds, limits, key, message, &kind) &&
          prepare_key_frame(key, bounds, faces, result->vertex_map, result->key_positions, &result->system, message,
                            order.get())) {
        t->result = std::move(result);
        t->ok = true;
      }
    } catch (...) {
      // Out of memory, say: the decoder does the work itself and meets the failure in its order.
    }
    t->done = true;
  });
  current_ = std::move(task);
}

std::unique_ptr<PreparedKeyFrame> KeyFramePrefetch::take(uint64_t offset, const std::vector<uint8_t>& payload) {
  if (!started_for(offset)) return nullptr;
  std::unique_ptr<Task> task = std::move(current_);
  task->thread.join();
  const bool same = task->ok && task->payload.size() == payload.size() &&
                    std::memcmp(task->payload.data(), payload.data(), payload.size()) == 0;
  return same ? std::move(task->result) : nullptr;
}

}  // namespace ltmc
