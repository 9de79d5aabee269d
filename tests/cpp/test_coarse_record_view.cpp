// Specification of becca::agent::CoarseRecordingView (the Agent's coarse_record_view;
// docs/algorithm.md, "Coarse recording view"): its schedule, when it sets or clears the
// engine's recording view, holding, and the rule's checks.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "becca/agent/coarse_record_view.hpp"
#include "becca/core/engine.hpp"

#include "test_states.hpp"

namespace {

using becca::CoActivation;
using becca::Engine;
using becca::agent::CoarseRecordingView;
using becca::agent::CoarseRecordViewConfig;
using S = becca::State<64>;
using becca_test::bits;

Engine<64> recording_engine(std::size_t n_bits) {
  becca::RecordingParams r;
  r.enabled = true;
  return Engine<64>({}, n_bits, r);
}

CoarseRecordViewConfig rule(std::int64_t first_update, bool only_if_refined = true) {
  CoarseRecordViewConfig c;
  c.min_support = 2;
  c.first_update = first_update;
  c.only_if_refined = only_if_refined;
  return c;
}

TEST(CoarseRecordingView, IsDueAtFirstUpdateTimesPowersOfTwo) {
  const CoarseRecordingView<64> view(rule(3), 4, bits({3}));
  std::vector<std::uint64_t> due;
  for (std::uint64_t s = 0; s < 50; ++s)
    if (view.due(s)) due.push_back(s);
  EXPECT_EQ(due, (std::vector<std::uint64_t>{3, 6, 12, 24, 48}));
}

// Bits 0, 1: a coarse one-hot pair; bits 2..5 fine bins inside them; bit 6 a command bit.
void observe_two_resolutions(const CoarseRecordingView<64>& view, CoActivation<64>& counts, Engine<64>& engine,
                             std::uint64_t& steps, int rounds) {
  for (int r = 0; r < rounds; ++r)
    for (int fine = 2; fine < 6; ++fine) {
      const S state = bits({fine < 4 ? 0 : 1, fine, 6});
      view.before_observe(counts, state, engine, steps++);
    }
}

TEST(CoarseRecordingView, SetsTheCoarseViewAtADueStepAndKeepsItWhileHeld) {
  Engine<64> engine = recording_engine(7);
  CoActivation<64> counts(7);
  CoarseRecordingView<64> view(rule(8), 7, bits({6}));
  std::uint64_t steps = 0;
  observe_two_resolutions(view, counts, engine, steps, 2);  // steps 0..7: not yet due
  EXPECT_EQ(engine.recording_view(), nullptr);
  EXPECT_EQ(counts.states(), 8u);
  observe_two_resolutions(view, counts, engine, steps, 1);  // step 8 is due
  ASSERT_NE(engine.recording_view(), nullptr);
  EXPECT_EQ(engine.recording_view()->first, bits({0, 1}));
  EXPECT_EQ(engine.recording_view()->rest, bits({0, 1, 6}));
  // Held: a due step changes nothing, even after the engine's view was replaced.
  view.set_held(true);
  engine.set_recording_view(bits({2}), bits({2, 6}));
  observe_two_resolutions(view, counts, engine, steps, 2);  // passes step 16
  EXPECT_EQ(engine.recording_view()->first, bits({2}));
  view.set_held(false);
  view.update(counts, engine);
  EXPECT_EQ(engine.recording_view()->first, bits({0, 1}));
}

TEST(CoarseRecordingView, WithoutRefinementsRecordsWholeStatesUnlessTheRuleSaysOtherwise) {
  // Two independent one-hot pairs: nothing refines anything.
  for (bool only_if_refined : {true, false}) {
    Engine<64> engine = recording_engine(5);
    engine.set_recording_view(bits({0}), bits({0, 4}));
    CoActivation<64> counts(5);
    const CoarseRecordingView<64> view(rule(1, only_if_refined), 5, bits({4}));
    for (int r = 0; r < 8; ++r) counts.observe(bits({r % 2, 2 + (r / 2) % 2, 4}));
    view.update(counts, engine);
    if (only_if_refined) {
      EXPECT_EQ(engine.recording_view(), nullptr);
    } else {
      ASSERT_NE(engine.recording_view(), nullptr);
      EXPECT_EQ(engine.recording_view()->first, bits({0, 1, 2, 3}));
    }
  }
}

TEST(CoarseRecordingView, RefusesBadRulesNamingTheKey) {
  for (auto bad : {std::pair<const char*, CoarseRecordViewConfig>{"min_support", rule(1)},
                   {"max_frequency", rule(1)}, {"first_update", rule(1)}}) {
    CoarseRecordViewConfig c = bad.second;
    const std::string key = bad.first;
    if (key == "min_support") c.min_support = 0;
    if (key == "max_frequency") c.max_frequency = 1.5;
    if (key == "first_update") c.first_update = std::int64_t{1} << 31;
    try {
      c.validate();
      ADD_FAILURE() << key << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("coarse_record_view['" + key + "']"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(CoarseRecordingView<64>(rule(1), 5, bits({5})), std::invalid_argument);
}

}  // namespace
