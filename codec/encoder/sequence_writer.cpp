#include "codec/encoder/sequence_writer.h"

#include "codec/encoder/gop_coding.h"
#include "format/container.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "format/texture_coordinates_chunk.h"

namespace ltmc {

SequenceWriter::SequenceWriter(PartSizes& sizes, std::vector<FrameRecord>* records)
    : sizes_(sizes), records_(records) {
  sizes_ = PartSizes{};
  if (records_) records_->clear();
}

void SequenceWriter::add_chunk(uint32_t type, const std::vector<uint8_t>& payload) {
  format::write_chunk(file_, type, payload);
  sizes_.container += format::kChunkOverhead;
}

void SequenceWriter::begin(const format::SequenceHeader& header, uint32_t connectivity_type,
                           const std::vector<uint8_t>& connectivity_payload,
                           const std::vector<uint8_t>& texture_coordinates) {
  format::write_file_header(file_, format::kWrittenMinorVersion);
  sizes_.container += format::kFileHeaderSize;
  const std::vector<uint8_t> payload = format::serialize(header);
  sizes_.container += payload.size();
  add_chunk(format::kSequenceHeaderChunk, payload);
  if (!texture_coordinates.empty()) {
    sizes_.texture_coordinates += texture_coordinates.size();
    add_chunk(format::kTextureCoordinatesChunk, texture_coordinates);
  }
  sizes_.connectivity += connectivity_payload.size();
  add_chunk(connectivity_type, connectivity_payload);
}

GopRecord SequenceWriter::add_gop(CodedGop& gop) {
  const PartSizes before = sizes_;
  GopRecord record = std::move(gop.record);
  if (gop.errors) record.errors = gop.errors->summary();
  format::KeyFrameChunk& chunk = gop.key_chunk;
  std::vector<uint32_t> map = std::move(chunk.vertex_map);
  chunk.has_vertex_map = map != previous_map_;
  if (chunk.has_vertex_map) chunk.vertex_map = map;
  previous_map_ = std::move(map);
  // Format 1.3: the modes go in an RMOD chunk after the KEYF, so that a player can show the key
  // frame before the modes, most of the GOP's bytes, have arrived.
  format::ResidualModesChunk modes_chunk{chunk.frame_index, std::move(chunk.modes), kSplitModeCoefficients};
  chunk.modes = {};
  chunk.split_mode_coefficients = kSplitModeCoefficients && modes_chunk.modes.mode_count > 0;
  chunk.mode_coefficients_depth_first = modes_chunk.modes.mode_count > 0;  // 1.7: the encoder's layout
  chunk.mode_values_by_mode = modes_chunk.modes.mode_count > 0;
  format::KeyFrameLayout key_layout;
  std::vector<uint8_t> payload = format::serialize(chunk, &key_layout);
  FrameRecord key_record;
  key_record.frame = chunk.frame_index;
  key_record.key_frame = true;
  key_record.bytes.key_frames = key_layout.geometry_bytes;
  key_record.bytes.anchors = key_layout.anchor_bytes;
  key_record.bytes.modes = key_layout.mode_bytes;
  key_record.bytes.container = key_layout.header_bytes + format::kChunkOverhead;
  sizes_.key_frames += key_layout.geometry_bytes;
  sizes_.anchors += key_layout.anchor_bytes;
  sizes_.modes += key_layout.mode_bytes;
  sizes_.container += key_layout.header_bytes;
  seek_index_.push_back({chunk.frame_index, taken_ + file_.size()});
  add_chunk(format::kKeyFrameChunk, payload);
  if (modes_chunk.modes.mode_count > 0) {
    payload = format::serialize(modes_chunk);
    const size_t frame_index_bytes = 4;
    key_record.bytes.modes += payload.size() - frame_index_bytes;
    key_record.bytes.container += frame_index_bytes + format::kChunkOverhead;
    sizes_.modes += payload.size() - frame_index_bytes;
    sizes_.container += frame_index_bytes;
    add_chunk(format::kResidualModesChunk, payload);
  }
  if (records_) records_->push_back(key_record);
  // One INTG (1.6) or an INTF per frame; the frames' records share out the chunks' bytes.
  for (const FrameRecord& record : gop.intermediate_records) {
    sizes_.labels += record.bytes.labels;
    sizes_.matrices += record.bytes.matrices;
    sizes_.anchors += record.bytes.anchors;
    sizes_.container += record.bytes.container;
    if (records_) records_->push_back(record);
  }
  for (const std::vector<uint8_t>& payload : gop.intermediate_payloads) {
    sizes_.container -= format::kChunkOverhead;  // add_chunk counts it again
    add_chunk(gop.intermediate_chunk_type, payload);
  }
  gop = CodedGop{};
  PartSizes& bytes = record.bytes;
  bytes.key_frames = sizes_.key_frames - before.key_frames;
  bytes.connectivity = sizes_.connectivity - before.connectivity;
  bytes.labels = sizes_.labels - before.labels;
  bytes.matrices = sizes_.matrices - before.matrices;
  bytes.anchors = sizes_.anchors - before.anchors;
  bytes.modes = sizes_.modes - before.modes;
  bytes.container = sizes_.container - before.container;
  return record;
}

std::vector<uint8_t> SequenceWriter::take_written() {
  taken_ += file_.size();
  return file_.take();
}

std::vector<uint8_t> SequenceWriter::finish(uint32_t frame_count) {
  std::vector<uint8_t> payload = format::serialize_seek_index(seek_index_);
  sizes_.container += payload.size();
  add_chunk(format::kSeekIndexChunk, payload);
  payload = format::serialize_final(frame_count);
  sizes_.container += payload.size();
  add_chunk(format::kFinalChunk, payload);
  return file_.take();
}

}  // namespace ltmc
