// Live encoding that keeps up (ltmc-enc --realtime): the search effort follows the coding time
// against the frames' time, and every effort still meets the target.
#include <catch2/catch.hpp>
#include <mutex>

#include "codec/encoder/live_encoder.h"
#include "codec/encoder/realtime_pace.h"
#include "test_files.h"

using namespace ltmc;

namespace {

// 60 frames at 30 fps on 2 threads: 4 thread-seconds.
constexpr uint32_t kFrames = 60;

RealtimePace pace_at(SearchEffort effort) {
  RealtimePace pace(30, 2);
  // From the first effort, a GOP well under its budget steps the effort up, one over it down.
  for (int i = 0; i < kSearchEffortCount && pace.next_plan().effort != effort; ++i)
    pace.record(kFrames, int(pace.next_plan().effort) < int(effort) ? 5.0 : 0.1, pace.next_plan().effort, {});
  REQUIRE(pace.next_plan().effort == effort);
  return pace;
}

}  // namespace

TEST_CASE("a realtime GOP's budget is its frames' time on every thread", "[realtime]") {
  CHECK(RealtimePace(30, 2).budget_seconds(60) == Approx(4.0));
  CHECK(RealtimePace(25, 1).budget_seconds(50) == Approx(2.0));
}

TEST_CASE("a realtime GOP over its budget lowers the search effort, far over by two steps", "[realtime]") {
  RealtimePace pace = pace_at(SearchEffort::kFromStart);
  pace.record(kFrames, 4.5, SearchEffort::kFromStart, {});
  CHECK(pace.next_plan().effort == SearchEffort::kStopWhenMet);
  pace = pace_at(SearchEffort::kFromStart);
  pace.record(kFrames, 6.5, SearchEffort::kFromStart, {});
  CHECK(pace.next_plan().effort == SearchEffort::kFewest);
  pace.record(kFrames, 20, SearchEffort::kFewest, {});  // no fewer than the fewest
  CHECK(pace.next_plan().effort == SearchEffort::kFewest);
}

TEST_CASE("a realtime GOP well under its budget raises the search effort, up to the full search", "[realtime]") {
  RealtimePace pace = pace_at(SearchEffort::kFewest);
  pace.record(kFrames, 3.0, SearchEffort::kFewest, {});  // within the budget, but not by enough
  CHECK(pace.next_plan().effort == SearchEffort::kFewest);
  pace.record(kFrames, 1.0, SearchEffort::kFewest, {});
  CHECK(pace.next_plan().effort == SearchEffort::kStopWhenMet);
  pace = pace_at(SearchEffort::kFull);
  pace.record(kFrames, 0.1, SearchEffort::kFull, {});
  CHECK(pace.next_plan().effort == SearchEffort::kFull);
}

TEST_CASE("a realtime GOP coded at once with another steps from the effort it was coded with", "[realtime]") {
  RealtimePace pace = pace_at(SearchEffort::kStopWhenMet);
  pace.record(kFrames, 5.0, SearchEffort::kStopWhenMet, {});
  pace.record(kFrames, 5.0, SearchEffort::kStopWhenMet, {});  // coded beside the first, at its effort
  CHECK(pace.next_plan().effort == SearchEffort::kFewest);
  pace.record(kFrames, 1.0, SearchEffort::kStopWhenMet, {});
  CHECK(pace.next_plan().effort == SearchEffort::kFromStart);
}

TEST_CASE("a realtime GOP's search starts from the last choice recorded", "[realtime]") {
  RealtimePace pace(30, 2);
  CHECK(pace.next_plan().effort == RealtimePace::kFirstEffort);
  CHECK_FALSE(pace.next_plan().start.has_value());
  pace.record(kFrames, 2.0, pace.next_plan().effort, TargetChoice{4, 9, 18, 10, 48});
  pace.record(kFrames, 2.0, pace.next_plan().effort, std::nullopt);  // a GOP without a target's choice
  REQUIRE(pace.next_plan().start.has_value());
  CHECK(pace.next_plan().start->level == 4);
  CHECK(pace.next_plan().start->key_frame_qp == 10);
  CHECK(pace.next_plan().start->extra_anchors == 48);
}

TEST_CASE("a realtime encode that cannot keep up searches least and still meets the target", "[realtime][live]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  FrameSource source = app::mesh_frame_source(sequence);
  EncoderOptions options;
  options.target.measure = EncoderTarget::Measure::kKg;
  options.target.value = 0.5;
  options.threads = 2;
  std::mutex mutex;
  std::vector<uint8_t> bytes;
  // A million frames a second: every GOP is over its budget, so the effort falls to the fewest.
  LiveEncoder encoder(options, sequence.faces, sequence.vertex_count, 8,
                      [&](const uint8_t* data, size_t size) {
                        std::lock_guard<std::mutex> lock(mutex);
                        bytes.insert(bytes.end(), data, data + size);
                        return true;
                      },
                      1e6);
  std::vector<double> frame;
  std::string error;
  for (uint32_t t = 0; t < sequence.files.size(); ++t) {
    REQUIRE(source(t, frame, error));
    REQUIRE(encoder.add_frame(frame));
  }
  INFO(encoder.error());
  REQUIRE(encoder.finish());
  const std::vector<GopPace> paces = encoder.gop_paces();
  REQUIRE(paces.size() == 5);
  CHECK(paces.back().effort == SearchEffort::kFewest);
  for (const GopPace& p : paces) CHECK(p.late());
  for (const GopRecord& g : encoder.gop_records()) {
    CHECK(g.target_met);
    CHECK(g.errors.kg_percent <= 0.5);
  }
}

TEST_CASE("a live encode without realtime keeps no pace", "[realtime][live]") {
  EncoderOptions options;
  LiveEncoder encoder(options, {0, 1, 2}, 3, 8, [](const uint8_t*, size_t) { return true; });
  CHECK(encoder.add_frame({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  REQUIRE(encoder.finish());
  CHECK(encoder.gop_paces().empty());
}

TEST_CASE("a live encode refuses a realtime rate that is not a rate", "[realtime][live]") {
  EncoderOptions options;
  LiveEncoder encoder(options, {0, 1, 2}, 3, 8, [](const uint8_t*, size_t) { return true; }, -30);
  CHECK_FALSE(encoder.error().empty());
  CHECK_FALSE(encoder.add_frame({0, 0, 0, 1, 0, 0, 0, 1, 0}));
}
