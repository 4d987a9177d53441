#include "codec/decoder/key_frame_prefetch.h"

#include <cstring>

#include "codec/common/key_frame_decoding.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/intermediate_gop_chunk.h"
#include "format/residual_modes_chunk.h"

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
                        key.vertex_map_by_neighbours ? &key.vertex_map_code : nullptr, vertex_map, key.loose_positions,
                        key_positions, error))
    return false;
  if (!system) return true;
  std::vector<uint8_t> face_used(header.face_count, 1);
  for (uint32_t j : key.skipped_faces) face_used[j] = 0;
  if (!system->build(key_positions, faces, face_used, key.anchors)) return error = system->error(), false;
  // Never the file's first GOP (GopDecoder::vertex_order says why).
  if (vertex_order && key.frame_index > 0) system->order_by(vertex_order->get());
  if (!system->factor()) return error = system->error(), false;
  return true;
}

KeyFramePrefetch::~KeyFramePrefetch() {
  retire_current();
  for (auto& task : retired_) task->thread.join();
}

void KeyFramePrefetch::drop_all() {
  retire_current();
  for (auto& task : retired_) task->thread.join();
  retired_.clear();
}

void KeyFramePrefetch::retire_current() {
  if (current_) retired_.push_back(std::move(current_));
}

namespace {

// The GOP's residual modes from its RMOD, as the decoder would form them at that chunk; null if
// anything is missing (the layout's coefficient order not built yet) or fails.
std::unique_ptr<PreparedModes> prepare_modes(const format::KeyFrameChunk& key, const std::vector<uint8_t>& payload,
                                             const format::SequenceHeader& bounds, const format::DecodeLimits& limits,
                                             const CoefficientOrder* const orders[2], uint32_t& frame_index) {
  format::ResidualModesChunk chunk;
  chunk.split_coefficients = key.split_mode_coefficients;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  const CoefficientOrder* order = orders[key.mode_coefficients_depth_first ? 1 : 0];
  if (!order || !format::parse(payload, bounds, limits, chunk, message, &kind)) return nullptr;
  auto modes = std::make_unique<PreparedModes>();
  const ModeLayout layout{key.mode_coefficients_depth_first, key.mode_values_by_mode};
  if (!GopDecoder::prepare_residual_modes(std::move(chunk.modes), layout, bounds.anchor_step, *order, *modes, message))
    return nullptr;
  frame_index = chunk.frame_index;
  return modes;
}

// The labels after the GOP's first intermediate frame (one per face: a GOP's first frame sends
// every face's), grouped into the system as its first solve would group them.
void group_first_labels(const format::KeyFrameChunk& key, uint32_t type, const std::vector<uint8_t>& payload,
                        const format::SequenceHeader& bounds, const format::DecodeLimits& limits,
                        ReconstructionSystem& system) {
  const uint32_t anchor_count = uint32_t(key.anchors.size());
  format::IntermediateFrameChunk frame;
  std::string message;
  if (type == format::kIntermediateFrameChunk) {
    if (!format::parse(payload, bounds, anchor_count, frame, message)) return;
  } else {
    format::IntermediateGopFrames frames;
    format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
    if (!frames.parse(payload, bounds, limits, anchor_count, message, &kind) || frames.frames_left() == 0) return;
    frames.next(frame);
  }
  std::vector<uint32_t> labels(bounds.face_count, 0);
  for (size_t i = 0; i < frame.changed_faces.size(); ++i) labels[frame.changed_faces[i]] = frame.new_labels[i];
  for (uint32_t label : labels)
    if (label >= frame.cluster_count) return;  // the decoder will refuse it, in its order
  system.group_labels(labels);
}

}  // namespace

void KeyFramePrefetch::start(GopStartChunks chunks, const format::SequenceHeader& bounds,
                             const format::DecodeLimits& limits, const std::vector<uint32_t>& faces,
                             const std::vector<uint32_t>& vertex_map, const GopDecoder& gop) {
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
  task->offset = chunks.key_offset;
  task->payload = std::move(chunks.key_payload);
  Task* t = task.get();
  // The thread reads only its task, copies of the header and limits, the decoder's faces, which no
  // one writes after open, and the coefficient orders built by now, which are never written again
  // (taken here, on the decoder's thread: one it builds later is not looked at). The decoder reads
  // the task only after joining the thread.
  const CoefficientOrder* orders[2] = {gop.coefficient_order(false), gop.coefficient_order(true)};
  t->thread = std::thread([t, bounds, limits, &faces, orders0 = orders[0], orders1 = orders[1], map = vertex_map,
                           order = gop.vertex_order(), rest = std::move(chunks)]() mutable {
    const CoefficientOrder* const coefficient_orders[2] = {orders0, orders1};
    try {
      format::KeyFrameChunk key;
      std::string message;
      format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
      auto result = std::make_unique<PreparedKeyFrame>();
      result->vertex_map = std::move(map);
      if (format::parse(t->payload, bounds, limits, key, message, &kind) &&
          prepare_key_frame(key, bounds, faces, result->vertex_map, result->key_positions, &result->system, message,
                            order.get())) {
        if (!rest.modes_payload.empty()) {
          result->modes =
              prepare_modes(key, rest.modes_payload, bounds, limits, coefficient_orders, result->modes_frame_index);
          result->modes_offset = rest.modes_offset;
          if (result->modes) result->modes_payload = std::move(rest.modes_payload);
        }
        if (!rest.first_frame_payload.empty())
          group_first_labels(key, rest.first_frame_type, rest.first_frame_payload, bounds, limits, result->system);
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
