// Specification of becca::agent::ContextProjection (the Agent's context_mask; docs/agent.md,
// "Context projection"): which tails a stored history adds, and the rule's checks.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "becca/agent/context_projection.hpp"
#include "becca/core/engine.hpp"

#include "test_states.hpp"

namespace {

using becca::Engine;
using becca::Event;
using becca::Goal;
using becca::agent::ContextProjection;
using S = becca::State<64>;
using becca_test::bits;

const Goal<64> kGoal(bits({9}));

TEST(ContextProjection, AStoredHistoryAddsEveryTailWithItsFirstElementReducedToTheMask) {
  Engine<64> engine({}, 10);
  const ContextProjection<64> projection(10, bits({0, 1}));
  engine.observe(bits({0, 5}), kGoal);
  engine.observe(bits({6}), kGoal);  // no context bit: its tail is left out
  engine.observe(bits({1, 7}), kGoal);
  ASSERT_EQ(engine.observe(bits({8, 9}), kGoal), Event::stored);
  EXPECT_EQ(projection.after_observe(engine, Event::stored), 2u);
  const auto& library = engine.library();
  ASSERT_EQ(library.size(), 3u);  // the stored history and two projected tails
  EXPECT_EQ(library.sequence(1), (std::vector<S>{bits({0}), bits({6}), bits({1, 7}), bits({8, 9})}));
  EXPECT_EQ(library.sequence(2), (std::vector<S>{bits({1}), bits({8, 9})}));
}

TEST(ContextProjection, OtherEventsAddNothingAndARepeatReinforces) {
  Engine<64> engine({}, 10);
  const ContextProjection<64> projection(10, bits({0}));
  engine.observe(bits({0, 5}), kGoal);
  engine.observe(bits({9}), kGoal);
  for (Event e : {Event::none, Event::following, Event::success, Event::failure})
    EXPECT_EQ(projection.after_observe(engine, e), 0u);
  EXPECT_EQ(engine.library().size(), 1u);
  EXPECT_EQ(projection.after_observe(engine, Event::stored), 1u);
  EXPECT_EQ(projection.after_observe(engine, Event::stored), 1u);  // passed to add, reinforced
  EXPECT_EQ(engine.library().size(), 2u);
}

TEST(ContextProjection, RefusesAnEmptyMaskABitOutsideNBitsAndAnotherEngine) {
  EXPECT_THROW(ContextProjection<64>(10, S{}), std::invalid_argument);
  EXPECT_THROW(ContextProjection<64>(10, bits({10})), std::invalid_argument);
  EXPECT_THROW(ContextProjection<64>(0, bits({0})), std::invalid_argument);
  Engine<64> engine({}, 12);
  EXPECT_THROW(ContextProjection<64>(10, bits({0})).after_observe(engine, Event::stored), std::invalid_argument);
}

TEST(ContextProjection, WorksOnAnEngineOfAnotherWidth) {
  Engine<128> engine({}, 10);
  const ContextProjection<64> projection(10, bits({0}));
  engine.observe(becca_test::bits<128>({0, 5}), Goal<128>(becca_test::bits<128>({9})));
  engine.observe(becca_test::bits<128>({9}), Goal<128>(becca_test::bits<128>({9})));
  EXPECT_EQ(projection.after_observe(engine, Event::stored), 1u);
  EXPECT_EQ(engine.library().sequence(1)[0], becca_test::bits<128>({0}));
}

}  // namespace
