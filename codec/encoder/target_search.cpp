// The target search (EncoderOptions::target): the settings with which one GOP meets a quality or
// a size, found in stages. First the cluster count and the residual modes' coefficient step
// (search_levels: each level's frames coded and its modes fitted once, try_level), with the mode
// count searched at each step (ModeStepSearch); then, at the best of them and on its labels, the
// key frame's Draco qp (search_key_frame_qp) and more anchors (search_anchors). A live encode that
// must keep up searches less (SearchPlan: one first count, the previous GOP's choice, fewer
// stages), but never stops short of a target that a finer setting would meet. Splitting a GOP
// that even its finest setting leaves short of the target is encode_gop_pieces' (gop_splitting.cpp).
#include "codec/encoder/target_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>

#include "codec/encoder/gop_coding.h"
#include "codec/encoder/mode_count_search.h"
#include "codec/encoder/parallel_for.h"
#include "format/container.h"

namespace ltmc {
namespace {

// With a target (EncoderOptions::target), the settings a GOP steps through, coarse to fine: its
// cluster count, and at each count one or more mode coefficient steps. A count's frames are coded
// and its residual modes fitted once, for all its steps; within each step the residual mode count
// is searched. The matrix step is the file's (SEQH holds it for every frame) and stays as given;
// the key frame's qp and the anchors are tried after the levels. The steps follow the best fixed settings at
// equal KG on the shared sequences (tests/bench/targets.sh), which pair 2^-8 with 32 to 128
// clusters and finer steps with 128 to 256; at the low rates of issue 23 (the SSDR KGs), the coarse
// levels chose 2^-6 and 2^-7 (pcow: 8 clusters at 2^-7, 9 % fewer bytes than at 2^-8). Since
// format 1.7 made the modes cheaper, 128 clusters also try 2^-9: crane's `--target bpvf=1` had
// stopped at 64 clusters with all 64 modes at 2^-9 (0.838 bpvf, KG 0.393 %), its next steps over
// the budget; at 128 it reaches 0.963 bpvf and KG 0.359 %.
struct TargetLevel {
  uint32_t clusters;
  std::array<int8_t, 5> mode_coefficient_step_log2;  // coarse to fine; 0 ends the list
};
constexpr TargetLevel kTargetLevels[] = {{4, {6, 7, 8}},       {8, {6, 7, 8}},  {16, {6, 7, 8, 9}},
                                         {32, {6, 7, 8, 9, 10}}, {64, {7, 8, 9, 10}}, {128, {8, 9, 10}},
                                         {256, {10, 12}}};
constexpr int kTargetLevelCount = int(sizeof kTargetLevels / sizeof kTargetLevels[0]);
constexpr int kFirstTargetLevel = 3;  // 32 clusters: the defaults' count, at both steps, then 64
// The key frame's qp a target may choose, around the asked one (--key-qp). Each one tried costs
// about a level.
constexpr int kLowestTargetKeyQp = 6, kHighestTargetKeyQp = 18;
// With a target, a GOP also tries kTargetAnchorFactor times the asked anchors.
constexpr uint32_t kTargetAnchorFactor = 3;

// One way to code the GOP: a level and a mode count, with what it gives.
struct TargetCandidate {
  int level = -1;
  uint32_t modes = 0;
  QuantisedModes quantised;  // the modes as fields hold them, if coded
  format::ResidualModeFields fields;
  // Measured only for a normal or vertex target (the normals only for the first); a KG or size
  // target reads the KG from the modes' fit (kg_percent).
  std::optional<ErrorAccumulator> errors;
  double kg_percent = 0;
  uint64_t bytes = 0;  // for a quality target, only once it is a level's choice
  double metric = 0;   // the target's measure: KG %, normal °, vertex error in L̄, or bpvf
  bool met = false;
};

// Which of two candidates to keep: one that meets the target before one that does not; among those
// that meet it, the smaller (or for bpvf, the one with the lower KG); among those that do not,
// the nearer.
bool better(const EncoderTarget& target, const TargetCandidate& a, const TargetCandidate& b) {
  if (b.level < 0) return true;
  if (a.met != b.met) return a.met;
  if (!a.met) return a.metric < b.metric;  // both above the target: the nearer
  if (target.measure == EncoderTarget::Measure::kBpvf) return a.kg_percent < b.kg_percent;
  return a.bytes < b.bytes;
}

// The context of one level's options, which must outlive it.
SequenceContext with_options(const SequenceContext& sequence, const EncoderOptions& options) {
  return SequenceContext{options,
                         sequence.faces,
                         sequence.key_faces,
                         sequence.vertex_count,
                         sequence.face_count,
                         sequence.anchor_step,
                         sequence.coefficient_order,
                         sequence.measure_errors,
                         sequence.connectivity_from_chosen_key,
                         sequence.threads};
}

// What every stage of one GOP's search reads.
struct SearchInput {
  const SequenceContext& sequence;
  uint32_t key;
  const GopFrames& frames;
  const EncoderTarget& target;
  bool size_target;
  // The candidates are measured for what the target needs (the chosen one for everything): the
  // normals only for a normal target, the positions frame by frame also for a vertex target. A KG
  // or size target reads the KG from the modes' fit instead.
  bool measure_normals;
  bool measure_positions;
  size_t intermediate_count;
  SearchEffort effort;
  std::optional<TargetChoice> start;  // where the search starts, if not where the whole search does
};

// One level coded: its frames (steps 3 to 6) and its residual modes fitted once for all its mode
// steps, at the finest of them, which finds the most modes (a coarser step's mode count search
// then takes fewer if that is cheaper).
struct LevelCoding {
  std::unique_ptr<GopDraft> draft;
  ResidualModeFit fit;
  uint64_t fixed_bytes = 0;  // its KEYF and INTF chunks
  // For KG from the fit: the GOP's KG sums without modes, which the fit's remaining energy then
  // corrects (a normal or vertex target measures every candidate instead).
  std::optional<ErrorAccumulator> without_modes;
  double fitted_energy = 0;
  double kg_with(double remaining_energy) const {
    const double error2 = without_modes->squared_error() - fitted_energy + remaining_energy;
    const double spread2 = without_modes->squared_spread();
    return spread2 > 0 ? 100.0 * std::sqrt(std::max(0.0, error2) / spread2) : 0.0;
  }
};

// The residual mode count at one mode step of a coded level: each count tried is measured once,
// and coded (its fields and bytes) only where the target needs it, a size target for every count
// and a quality target for the step's choice.
class ModeStepSearch {
 public:
  ModeStepSearch(const SearchInput& input, int level, const SequenceContext& at_step, const GopBasis& basis,
                 LevelCoding& coding)
      : in_(input),
        level_(level),
        at_step_(at_step),
        basis_(basis),
        coding_(coding),
        fit_options_(mode_fit_options(at_step, input.intermediate_count, at_step.options.residual_modes)),
        tried_(coding.fit.modes() + 1) {
    steps_.coefficient_step_shift = at_step.coefficient_step_shift();
    steps_.mode_step_log2 = at_step.options.mode_value_step_log2;
  }

  // The step's candidate: the fewest modes that meet a quality, the most that fit a size (searched
  // from `hint`, another draft's choice, if given), coded and judged.
  TargetCandidate choose(std::optional<uint32_t> hint) {
    auto meets = [&](uint32_t r) { return at(r).met; };
    const uint32_t most = coding_.fit.modes();
    const uint32_t chosen = hint ? choose_mode_count_near(in_.size_target, most, *hint, meets)
                                 : choose_mode_count(in_.size_target, most, meets);
    TargetCandidate& candidate = at(chosen);
    restore(candidate, chosen);
    if (!in_.size_target) {
      code(candidate);
      judge(candidate);
    }
    return std::move(candidate);
  }

 private:
  // The candidate with r modes (0 .. fit.modes()), tried once.
  TargetCandidate& at(uint32_t r) {
    if (!tried_[r]) {
      TargetCandidate c;
      c.level = level_;
      const bool quantised = r > 0 && coding_.fit.quantise(r, in_.sequence.coefficient_order, fit_options_, c.quantised);
      c.modes = quantised ? c.quantised.modes : 0;
      if (!quantised) c.quantised = QuantisedModes{};
      measure(c);
      if (in_.size_target) code(c);
      judge(c);
      // Kept without its coefficients and fields (a value per vertex and mode each, the most the
      // search held): the chosen one forms them again (restore).
      c.quantised = QuantisedModes{};
      c.fields = format::ResidualModeFields{};
      tried_[r] = std::move(c);
    }
    return *tried_[r];
  }

  // The chosen candidate's coefficients (and with a size target its fields) as at(r) formed them:
  // the fit quantises alike every time.
  void restore(TargetCandidate& c, uint32_t r) {
    if (c.modes == 0) return;
    coding_.fit.quantise(r, in_.sequence.coefficient_order, fit_options_, c.quantised);
    if (in_.size_target) code_modes(at_step_, c.quantised, in_.intermediate_count, c.fields);
  }

  // Its quality, from its quantised modes.
  void measure(TargetCandidate& c) {
    if (in_.measure_positions) {
      c.errors = measure_gop(at_step_, in_.frames, basis_.state.decoded, coding_.draft->residuals,
                             c.modes > 0 ? &c.quantised : nullptr, steps_, in_.measure_normals);
      c.kg_percent = c.errors->summary().kg_percent;
    } else {
      c.kg_percent =
          coding_.kg_with(c.modes > 0 ? coding_.fit.remaining_energy(c.quantised, fit_options_.coefficient_step)
                                      : coding_.fitted_energy);
    }
  }

  // Its fields and bytes.
  void code(TargetCandidate& c) {
    if (c.modes > 0 && !code_modes(at_step_, c.quantised, in_.intermediate_count, c.fields)) {
      c.modes = 0;  // a coefficient too far from its prediction to send: no modes
      c.quantised = QuantisedModes{};
      measure(c);
    }
    c.bytes = coding_.fixed_bytes + modes_chunk_bytes(in_.key, c.fields);
  }

  void judge(TargetCandidate& c) const {
    ErrorSummary summary;
    if (c.errors)
      summary = c.errors->summary();
    else
      summary.kg_percent = c.kg_percent;
    c.metric = target_figure(in_.target, summary, c.bytes, in_.sequence.vertex_count, uint32_t(in_.frames.size()));
    c.met = c.metric <= in_.target.value;
  }

  const SearchInput& in_;
  int level_;
  const SequenceContext& at_step_;
  const GopBasis& basis_;
  LevelCoding& coding_;
  const ModeFitOptions fit_options_;
  std::vector<std::optional<TargetCandidate>> tried_;
  format::ResidualModeFields steps_;  // the modes' steps, for measuring before their fields are coded
};

// One level coded and its steps' candidates chosen (TargetSearch::trial), not yet compared with
// the best so far (TargetSearch::take): trials of one search can then run at once, since only
// the comparison depends on the trials before.
struct LevelTrial {
  int level = -1;
  std::shared_ptr<GopBasis> basis;
  LevelCoding coding;
  std::vector<EncoderOptions> step_options;  // per mode step, coarse to fine
  std::vector<TargetCandidate> candidates;   // per mode step
  bool coded = false;                        // false: code_level failed, with `error`
  std::string error;
};

class TargetSearch {
 public:
  TargetSearch(const SearchInput& input, CodedGop& gop) : in_(input), gop_(gop) {}

  bool run(CodedKeyFrame* precoded) {
    // The first key frame fixed the file's faces: at another qp, it must come out of Draco with
    // the same ones (key_frame_trial).
    if (precoded) first_key_ = *precoded;
    // The key frame and the trajectories are the same at every level.
    basis_ = std::make_shared<GopBasis>();
    if (!prepare_gop(in_.sequence, in_.key, in_.frames, precoded, *basis_, gop_.error)) return false;
    if (!search_levels()) return false;
    search_key_frame_qp();
    search_anchors();
    finish();
    return true;
  }

 private:
  // The defaults' cluster count at both steps and the next finer level first, since the cost
  // need not fall steadily either way; then on from the best of them (coarser from the first,
  // finer from the others) while that keeps improving. A quality target not met yet: finer until
  // it is. A size target over budget: coarser until it fits. False on an error (in gop.error).
  // With several threads, two levels are coded at once: the first probes, then each level with
  // the one after it, which is taken only if the search goes on to it (else its work is lost).
  // Below the full effort, one first level (the start's, else the defaults' count), from which a
  // target met is bettered the way it can be (a quality by coarser levels, a size by finer), at
  // SearchEffort::kStopWhenMet not at all.
  bool search_levels() {
    const bool full = in_.effort == SearchEffort::kFull;
    const int first = !full && in_.start ? in_.start->level : kFirstTargetLevel;
    const std::vector<int> first_levels = full ? std::vector<int>{first, first + 1} : std::vector<int>{first};
    const int parallel = in_.sequence.threads > 1 ? 2 : 1;
    std::vector<LevelTrial> probes = level_trials(first_levels);
    for (LevelTrial& probe : probes)
      if (!take(probe).has_value()) return false;
    int direction = full ? (best_.level > first ? +1 : -1) : (in_.size_target ? +1 : -1);
    if (!best_.met) direction = in_.size_target ? -1 : +1;
    if (best_.met && in_.effort >= SearchEffort::kStopWhenMet) return true;
    auto in_range = [](int level) { return level >= 0 && level < kTargetLevelCount; };
    std::vector<LevelTrial> ahead;  // trials of the next levels, coded at once
    for (int level = direction > 0 ? first_levels.back() + 1 : first - 1; in_range(level); level += direction) {
      if (ahead.empty()) {
        std::vector<int> levels;
        for (int l = level; in_range(l) && int(levels.size()) < parallel; l += direction) levels.push_back(l);
        ahead = level_trials(levels);
      }
      LevelTrial trial = std::move(ahead.front());
      ahead.erase(ahead.begin());
      const std::optional<bool> improved = take(trial);
      if (!improved.has_value()) return false;
      const bool still_missing = !best_.met && (in_.size_target ? direction < 0 : direction > 0);
      if (!*improved && !still_missing) break;
    }
    return true;
  }

  // The levels' trials at the asked key frame, coded at once on the GOP's threads. The start's
  // level searches its mode count from the start's, and at SearchEffort::kFewest tries only the
  // start's mode step.
  std::vector<LevelTrial> level_trials(const std::vector<int>& levels) const {
    std::vector<LevelTrial> trials(levels.size());
    const uint32_t threads = threads_per_task(in_.sequence.threads, levels.size());
    parallel_for(levels.size(), in_.sequence.threads, [&](size_t i) {
      std::optional<uint32_t> modes_hint;
      int only_step = 0;
      if (in_.start && in_.start->level == levels[i]) {
        modes_hint = in_.start->residual_modes;
        if (in_.effort >= SearchEffort::kFewest) only_step = in_.start->mode_coefficient_step_log2;
      }
      trials[i] = trial(levels[i], in_.sequence.options, basis_, threads, only_step, nullptr, modes_hint);
    });
    return trials;
  }

  // Codes the GOP at one level on `basis` (its key frame coded with key_options) with `threads`,
  // and chooses each of its mode steps' candidates. With `only_step`, at that one of the level's
  // steps, with `labels_from`, on its labels, and with a `modes_hint`, searching the mode count
  // from there. Reads nothing the search changes: trials may run at once.
  LevelTrial trial(int level, const EncoderOptions& key_options, const std::shared_ptr<GopBasis>& basis,
                   uint32_t threads, int only_step = 0, const GopDraft* labels_from = nullptr,
                   std::optional<uint32_t> modes_hint = std::nullopt) const {
    LevelTrial result;
    result.level = level;
    result.basis = basis;
    TargetLevel setting = kTargetLevels[level];
    if (only_step != 0) setting.mode_coefficient_step_log2 = {int8_t(only_step)};
    EncoderOptions options = key_options;
    options.clusters = setting.clusters;
    options.residual_modes = format::kMaxResidualModes;
    for (int8_t step : setting.mode_coefficient_step_log2)
      if (step != 0) options.mode_coefficient_step_log2 = step;  // the finest
    const SequenceContext at_finest = with_options(in_.sequence, options).with_threads(threads);
    if (!code_level(at_finest, *basis, labels_from, result.coding, result.error)) return result;
    result.coded = true;
    for (int8_t step : setting.mode_coefficient_step_log2) {
      if (step == 0) break;
      options.mode_coefficient_step_log2 = step;
      result.step_options.push_back(options);
    }
    // The steps' mode count searches, at once: they share the level's fit, read only once its
    // quantised basis is formed (the mode step is the same for all).
    const size_t steps = result.step_options.size();
    if (!steps) return result;
    result.coding.fit.prepare(mode_fit_options(at_finest, in_.intermediate_count, options.residual_modes));
    result.candidates.resize(steps);
    parallel_for(steps, threads, [&](size_t i) {
      const SequenceContext at_step = with_options(in_.sequence, result.step_options[i]);
      result.candidates[i] = ModeStepSearch(in_, level, at_step, *basis, result.coding).choose(modes_hint);
    });
    return result;
  }

  // A trial compared with the best so far, step by step, and kept where it is better: whether
  // it was, or nothing if it could not be coded (its error then in gop.error).
  std::optional<bool> take(LevelTrial& trial) {
    if (!trial.coded) {
      gop_.error = trial.error;
      return std::nullopt;
    }
    bool improved = false;
    for (size_t i = 0; i < trial.candidates.size(); ++i) {
      if (!better(in_.target, trial.candidates[i], best_)) continue;
      best_ = std::move(trial.candidates[i]);
      best_options_ = trial.step_options[i];
      improved = true;
    }
    if (improved) {
      best_draft_ = std::move(trial.coding.draft);
      best_basis_ = trial.basis;
    }
    // What the best does not keep goes now, not with the trial (a probe lives on in the search).
    trial.coding = LevelCoding{};
    trial.candidates.clear();
    trial.basis.reset();
    return improved;
  }

  // A level's frames at `at_finest` (its finest mode step) and the fit of its modes.
  bool code_level(const SequenceContext& at_finest, const GopBasis& basis, const GopDraft* labels_from,
                  LevelCoding& coding, std::string& error) const {
    coding.draft = std::make_unique<GopDraft>();
    const EncoderOptions& options = at_finest.options;
    if (!code_gop_frames(at_finest, in_.key, in_.frames, basis, true, *coding.draft, error, labels_from))
      return false;
    const ModeFitOptions fit_options = mode_fit_options(at_finest, in_.intermediate_count, options.residual_modes);
    if (in_.intermediate_count > 0 && fit_options.modes > 0 && !coding.fit.fit(coding.draft->residuals, fit_options))
      coding.fit = ResidualModeFit{};
    coding.fixed_bytes = key_chunk_bytes(basis) + intermediate_chunk_bytes(*coding.draft);
    if (!in_.measure_positions) {
      coding.without_modes =
          measure_gop(in_.sequence, in_.frames, basis.state.decoded, coding.draft->residuals, nullptr, {}, false);
      coding.fitted_energy = coding.fit.energy();
    }
    return true;
  }

  // The key frame's qp: steps one way (finer first where more bits are wanted, a quality missed
  // or a size not spent) for as long as each improves, else the other way likewise. At low rates
  // the key frame is most of the GOP, and a coarser one costs fewer bits than the modes it makes
  // necessary, several steps down (elephant-gallop at kg=0.84: qp 14 -> 9). With several threads
  // the first step each way is coded at once (both start from the same best); the second is
  // taken only if the first did not improve.
  void search_key_frame_qp() {
    if (in_.effort >= SearchEffort::kFewest) return;  // the asked qp (the start's)
    const bool want_more = in_.size_target ? best_.met : !best_.met;
    const int asked_qp = key_frame_qp_of(in_.sequence.options);
    const uint32_t asked_anchors = in_.sequence.options.extra_anchors;
    const int first_direction = want_more ? +1 : -1;
    auto qp_allowed = [](int qp) { return qp >= kLowestTargetKeyQp && qp <= kHighestTargetKeyQp; };
    std::vector<int> first_steps;
    for (int direction : {first_direction, -first_direction})
      if (qp_allowed(asked_qp + direction) && (in_.sequence.threads > 1 || first_steps.empty()))
        first_steps.push_back(asked_qp + direction);
    std::vector<std::optional<LevelTrial>> first_trials(first_steps.size());
    const uint32_t threads = threads_per_task(in_.sequence.threads, first_steps.size());
    parallel_for(first_steps.size(), in_.sequence.threads,
                 [&](size_t i) { first_trials[i] = key_frame_trial(first_steps[i], asked_anchors, threads); });
    for (int direction : {first_direction, -first_direction}) {
      int qp = asked_qp + direction;
      // At SearchEffort::kStopWhenMet one step each way at most: over GOPs, each starting from the
      // one before, the qp still walks to where it pays.
      const int most_steps = in_.effort >= SearchEffort::kStopWhenMet ? 1 : kHighestTargetKeyQp - kLowestTargetKeyQp;
      while (qp_allowed(qp) && std::abs(qp - asked_qp) <= most_steps) {
        std::optional<LevelTrial> trial;
        const auto ready = std::find(first_steps.begin(), first_steps.end(), qp);
        if (qp == asked_qp + direction && ready != first_steps.end())
          trial = std::move(first_trials[size_t(ready - first_steps.begin())]);
        else
          trial = key_frame_trial(qp, asked_anchors, in_.sequence.threads);
        if (!take_key_frame(trial)) break;
        qp += direction;
      }
      if (qp != asked_qp + direction) break;  // that way improved
    }
  }

  // Then more anchors, which tie the solve closer to the original where the clusters follow the
  // motion loosely (horse-gallop at kg=0.184: 3 % fewer bytes with 48 instead of 16).
  void search_anchors() {
    if (in_.effort != SearchEffort::kFull) return;  // the asked anchors (the start's)
    const uint32_t asked_anchors = in_.sequence.options.extra_anchors;
    if (asked_anchors > 0) {
      std::optional<LevelTrial> trial =
          key_frame_trial(key_frame_qp_of(best_options_), asked_anchors * kTargetAnchorFactor, in_.sequence.threads);
      take_key_frame(trial);
    }
  }

  // The GOP with its key frame at `qp` and with `extra_anchors`, at the best level and step and
  // on its labels, coded with `threads`: nothing if that key frame is not taken. A key frame whose
  // coding fails is not, nor a first one that would change the file's faces (its Draco faces in
  // input vertices) or, if CONK is already written, the points CONK lists. Its vertex map may
  // differ (at another qp, position matching pairs coincident or close vertices otherwise): KEYF
  // carries it, and the decoder reads the faces through the first KEYF's map. Reads nothing the
  // search changes between two of its steps that are taken: trials may run at once.
  std::optional<LevelTrial> key_frame_trial(int qp, uint32_t extra_anchors, uint32_t threads) const {
    EncoderOptions key_options = best_options_;
    key_options.key_frame_qp = qp;
    key_options.extra_anchors = extra_anchors;
    const SequenceContext at_key = with_options(in_.sequence, key_options).with_threads(threads);
    std::optional<CodedKeyFrame> coded;
    if (first_key_ && qp == key_frame_qp_of(in_.sequence.options)) {
      coded = *first_key_;  // the first key frame as the file began with it
    } else if (first_key_) {
      coded.emplace();
      std::string ignored;
      std::vector<double> scratch;
      if (!encode_key_frame(in_.frames[0].positions(scratch), in_.sequence.key_faces, qp, *coded, ignored) ||
          coded->faces != first_key_->faces ||
          (!in_.sequence.connectivity_from_chosen_key && coded->point_vertices != first_key_->point_vertices))
        return std::nullopt;
    }
    auto key_basis = std::make_shared<GopBasis>();
    std::string ignored;
    if (!prepare_gop(at_key, in_.key, in_.frames, coded ? &*coded : nullptr, *key_basis, ignored, false))
      return std::nullopt;
    // The best draft's labels, carried over if the key frame at this qp skips other faces.
    GopDraft carried;
    const GopDraft* labels = best_draft_.get();
    if (key_basis->state.used != best_basis_->state.used) {
      carried.labellings = carry_labels(best_draft_->labellings, best_basis_->state.used, *key_basis,
                                        in_.sequence.faces, in_.frames, threads);
      labels = &carried;
    }
    return trial(best_.level, key_options, key_basis, threads, best_options_.mode_coefficient_step_log2, labels,
                 best_.modes);
  }

  // A key frame's trial taken if it is better: whether it was. A trial that failed leaves the
  // GOP its best so far, and what it said is dropped.
  bool take_key_frame(std::optional<LevelTrial>& trial) {
    if (!trial) return false;
    const bool improved = take(*trial).value_or(false);
    gop_.error.clear();
    return improved;
  }

  // The best setting's chunks, measured in full as the decoder will give them where the encoder
  // measures errors: the figure the GOP is said to reach.
  void finish() {
    const SequenceContext chosen_context = with_options(in_.sequence, best_options_);
    double figure = best_.metric;
    if (in_.sequence.measure_errors && !in_.measure_normals) {
      best_.errors = measure_gop(chosen_context, in_.frames, best_basis_->state.decoded, best_draft_->residuals,
                                 best_.modes > 0 ? &best_.quantised : nullptr, best_.fields);
      figure = target_figure(in_.target, best_.errors->summary(), best_.bytes, in_.sequence.vertex_count,
                             uint32_t(in_.frames.size()));
    }
    finish_gop(chosen_context, in_.key, in_.frames, *best_basis_, *best_draft_, best_.fields,
               in_.sequence.measure_errors ? std::move(best_.errors) : std::nullopt, gop_);
    gop_.record.target_met = figure <= in_.target.value;
    gop_.target_figure = figure;
    gop_.target_choice = TargetChoice{best_.level, best_options_.mode_coefficient_step_log2, best_.modes,
                                      key_frame_qp_of(best_options_), best_options_.extra_anchors};
  }

  const SearchInput& in_;
  CodedGop& gop_;
  std::optional<CodedKeyFrame> first_key_;
  std::shared_ptr<GopBasis> basis_;  // the GOP's key frame at the asked qp and anchors
  TargetCandidate best_;
  std::unique_ptr<GopDraft> best_draft_;
  std::shared_ptr<GopBasis> best_basis_;
  EncoderOptions best_options_;
};

}  // namespace

double target_figure(const EncoderTarget& target, const ErrorSummary& errors, uint64_t bytes, uint32_t vertex_count,
                     uint32_t frames) {
  switch (target.measure) {
    case EncoderTarget::Measure::kKg:
      return errors.kg_percent;
    case EncoderTarget::Measure::kNormal:
      return errors.normal_error_deg;
    case EncoderTarget::Measure::kVertex:
      return errors.max_vertex_error;
    case EncoderTarget::Measure::kBpvf:
    case EncoderTarget::Measure::kNone:
      break;
  }
  return 8.0 * double(bytes) / (double(vertex_count) * double(frames));
}

uint32_t most_target_clusters() {
  uint32_t most = 0;
  for (const TargetLevel& level : kTargetLevels) most = std::max(most, level.clusters);
  return most;
}

bool encode_gop_for_target(const SequenceContext& sequence, uint32_t key, const GopFrames& frames,
                           CodedKeyFrame* precoded, CodedGop& gop, const SearchPlan& plan) {
  const EncoderTarget& target = sequence.options.target;
  const bool measure_normals = target.measure == EncoderTarget::Measure::kNormal;
  // A start asks for its key frame qp and anchors instead of the options' (where the qp search
  // then steps from); a first key frame coded already keeps the asked ones.
  const bool from_start = plan.effort != SearchEffort::kFull && plan.start && !precoded;
  EncoderOptions started = sequence.options;
  if (from_start) {
    started.key_frame_qp = plan.start->key_frame_qp;
    started.extra_anchors = plan.start->extra_anchors;
  }
  const SequenceContext at_start = with_options(sequence, started);
  const SearchInput input{from_start ? at_start : sequence,
                          key,
                          frames,
                          target,
                          target.measure == EncoderTarget::Measure::kBpvf,
                          measure_normals,
                          measure_normals || target.measure == EncoderTarget::Measure::kVertex,
                          frames.size() - 1,
                          plan.effort,
                          from_start ? plan.start : std::nullopt};
  return TargetSearch(input, gop).run(precoded);
}

}  // namespace ltmc
