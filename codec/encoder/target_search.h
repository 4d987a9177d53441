#pragma once
// With a target (EncoderOptions::target): the search for the settings with which one GOP meets it
// (target_search.cpp, its stages described there).
#include <cstdint>
#include <vector>

#include "codec/encoder/gop_encoder.h"

namespace ltmc {

// Codes the GOP whose key frame is frames[0] (frames[m] is frame key + m; `precoded`, if given,
// is its key frame, already coded, and taken) with the cheapest setting that meets the target (for
// a size, the most accurate within it), or the nearest if none does: gop.record.target_met and
// gop.target_figure say which, gop.target_choice what it chose. `plan` says how hard it searches
// (search_effort.h); its start is taken only without `precoded` (a first key frame already coded at
// the asked qp). False with gop.error naming the frame.
bool encode_gop_for_target(const SequenceContext& sequence, uint32_t key, const GopFrames& frames,
                           CodedKeyFrame* precoded, CodedGop& gop, const SearchPlan& plan = {});

// The most clusters a target's settings can choose.
uint32_t most_target_clusters();

}  // namespace ltmc
