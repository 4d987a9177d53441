// A GOP that misses its target even at its finest setting, coded again as shorter GOPs
// (gop_encoder.h: encode_gop_pieces).
#include <algorithm>
#include <optional>

#include "codec/encoder/gop_encoder.h"
#include "codec/encoder/parallel_for.h"

namespace ltmc {

bool encode_gop_pieces(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, CodedKeyFrame* precoded,
                       std::vector<CodedGop>& pieces, const SearchPlan& plan) {
  const EncoderTarget& target = sequence.options.target;
  const bool size_target = target.measure == EncoderTarget::Measure::kBpvf;
  const bool may_split = target.measure != EncoderTarget::Measure::kNone && frames.size() >= 2 * kShortestSplitGop;
  std::optional<CodedKeyFrame> precoded_copy;  // the first half's key frame is the same frame
  if (may_split && precoded) precoded_copy = *precoded;
  CodedGop whole;
  if (!encode_gop(sequence, key, frames, precoded, whole, plan)) {
    pieces.push_back(std::move(whole));
    return false;
  }
  // A quality missed, or a size left far from spent, even at the finest setting.
  const bool split = may_split && (size_target ? whole.target_figure < kUnspentSize * target.value && whole.errors
                                               : !whole.record.target_met);
  if (!split) {
    pieces.push_back(std::move(whole));
    return true;
  }
  const size_t half = frames.size() / 2;
  const GopFrames first(frames.begin(), frames.begin() + half);  // the frames shared, not copied
  const GopFrames second(frames.begin() + half, frames.end());
  // The halves at once, each on its share of the GOP's threads; the first one's failure is the
  // one reported, as when they are coded one after the other.
  std::vector<CodedGop> halves, second_halves;
  uint8_t coded[2] = {0, 0};
  const SequenceContext each_half = sequence.with_threads(threads_per_task(sequence.threads, 2));
  parallel_for(2, sequence.threads, [&](size_t i) {
    coded[i] = i == 0 ? encode_gop_pieces(each_half, key, first, precoded_copy ? &*precoded_copy : nullptr, halves, plan)
                      : encode_gop_pieces(each_half, key + uint32_t(half), second, nullptr, second_halves, plan);
  });
  if (!coded[0] || !coded[1]) {
    pieces.push_back(std::move(coded[0] ? second_halves.back() : halves.back()));
    return false;
  }
  for (CodedGop& piece : second_halves) halves.push_back(std::move(piece));
  bool keep = false;
  if (size_target) {
    // Kept if the pieces together stay within the size and come nearer the original.
    double bits = 0;
    bool measured = true;
    ErrorAccumulator errors(sequence.faces);
    for (const CodedGop& piece : halves) {
      bits += piece.target_figure * double(piece.record.frames);
      if (piece.errors) errors.append(*piece.errors); else measured = false;
    }
    keep = measured && bits <= target.value * double(frames.size()) &&
           errors.summary().kg_percent < whole.errors->summary().kg_percent;
  } else {
    // Kept if every piece meets the quality, or the farthest is nearer to it than the whole GOP.
    bool all_met = true;
    double farthest = 0;
    for (const CodedGop& piece : halves) {
      all_met = all_met && piece.record.target_met;
      farthest = std::max(farthest, piece.target_figure);
    }
    keep = all_met || farthest < whole.target_figure;
  }
  if (keep) {
    for (CodedGop& piece : halves) pieces.push_back(std::move(piece));
  } else {
    pieces.push_back(std::move(whole));
  }
  return true;
}

}  // namespace ltmc
