#include "codec/encoder/gop_encoder.h"

#include <memory>

#include "codec/encoder/gop_coding.h"
#include "codec/encoder/target_search.h"

namespace ltmc {
namespace {

// The fixed settings: the options as given.
bool encode_gop_as_set(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, CodedKeyFrame* precoded,
                       CodedGop& gop) {
  const size_t intermediate_count = frames.size() - 1;
  const bool with_modes = sequence.options.residual_modes > 0 && intermediate_count > 0;
  auto basis = std::make_unique<GopBasis>();
  auto draft = std::make_unique<GopDraft>();
  if (!prepare_gop(sequence, key, frames, precoded, *basis, gop.error) ||
      !code_gop_frames(sequence, key, frames, *basis, with_modes || sequence.measure_errors, *draft, gop.error, nullptr,
                       basis.get()))
    return false;
  // What the solves needed and the modes do not: the key frame's factorisation.
  basis->state.system = ReconstructionSystem{};
  QuantisedModes modes;
  format::ResidualModeFields fields;
  bool modes_coded = false;
  if (with_modes) {
    const ModeFitOptions fit = mode_fit_options(sequence, intermediate_count, sequence.options.residual_modes);
    ResidualModeFit mode_fit;
    if (fit.modes > 0 && mode_fit.fit(draft->residuals, fit)) {
      mode_fit.prepare(fit);
      // The quantisation reads the residuals no more: unless they are measured, they go first.
      if (!sequence.measure_errors) draft->residuals = ResidualTrajectories{};
      modes_coded = mode_fit.quantise(fit.modes, sequence.coefficient_order, fit, modes) &&
                    code_modes(sequence, modes, intermediate_count, fields);
    }
  }
  std::optional<ErrorAccumulator> errors;
  if (sequence.measure_errors)
    errors = measure_gop(sequence, frames, basis->state.decoded, draft->residuals, modes_coded ? &modes : nullptr,
                         fields);
  finish_gop(sequence, key, frames, *basis, *draft, fields, std::move(errors), gop);
  return true;
}

}  // namespace

uint32_t most_clusters(const EncoderOptions& options) {
  if (options.target.measure == EncoderTarget::Measure::kNone) return options.clusters;
  return most_target_clusters();
}

bool encode_gop(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, CodedKeyFrame* precoded,
                CodedGop& gop, const SearchPlan& plan) {
  if (sequence.options.target.measure != EncoderTarget::Measure::kNone)
    return encode_gop_for_target(sequence, key, frames, precoded, gop, plan);
  return encode_gop_as_set(sequence, key, frames, precoded, gop);
}

}  // namespace ltmc
