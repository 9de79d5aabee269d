// Specification of narrowing failed plans (narrowing.hpp; docs/algorithm.md, "Narrowing failed
// plans") and of the engine's last judgement it reads.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "becca/core/engine.hpp"
#include "becca/core/narrowing.hpp"
#include "becca/core/sequence_library.hpp"

#include "test_states.hpp"

namespace {

using becca::PlanNarrowing;
using S = becca::State<64>;
using becca_test::bits;

struct Fixture {
  becca::SequenceLibrary<64> library{becca::LearningParams{}, 8};
  std::uint64_t plan = library.add(std::vector<S>{bits({2}), bits({0, 3}), bits({7})}).id;
  PlanNarrowing<64> narrowing{2};
  S eligible = bits({2, 3, 4, 5, 6, 7});  // bits 0 and 1: commands, never required

  // Follow the plan from `start`; the engine's judgement (success or not) comes back.
  bool run(const S& start, bool success) {
    narrowing.follow(library, plan, start);
    return narrowing.judged(library, plan, success, [&] { return eligible; });
  }
  std::vector<std::uint64_t> with_first(const S& first) const {
    std::vector<std::uint64_t> out;
    for (const auto id : library.ids())
      if (library.sequence(id).front() == first) out.push_back(id);
    return out;
  }
};

TEST(PlanNarrowing, AFailureAfterEnoughSuccessesAddsACopyRequiringTheCommonBits) {
  Fixture f;
  EXPECT_FALSE(f.run(bits({1, 2, 4}), true));
  EXPECT_FALSE(f.run(bits({2, 4, 6}), true));
  const double weight = f.library.weight(f.plan);
  EXPECT_TRUE(f.run(bits({2}), false));
  EXPECT_EQ(f.narrowing.narrowed(), 1u);
  const auto copies = f.with_first(bits({2, 4}));
  ASSERT_EQ(copies.size(), 1u);
  EXPECT_DOUBLE_EQ(f.library.weight(copies[0]), weight);
  const auto sequence = f.library.sequence(copies[0]);
  EXPECT_EQ(sequence[1], bits({0, 3}));
  EXPECT_EQ(sequence[2], bits({7}));
}

TEST(PlanNarrowing, NeedsEnoughSuccessesAMissingEligibleBitAndThePlanFollowed) {
  Fixture f;
  EXPECT_FALSE(f.run(bits({2, 4}), true));
  EXPECT_FALSE(f.run(bits({2}), false));  // one success: fewer than 2
  EXPECT_FALSE(f.run(bits({2, 4}), true));
  EXPECT_FALSE(f.run(bits({2, 4, 5}), false));  // nothing missing
  f.eligible = bits({5});
  EXPECT_FALSE(f.run(bits({2}), false));  // bit 4 missing but not eligible
  f.narrowing.follow(f.library, f.plan, bits({2}));
  EXPECT_FALSE(f.narrowing.judged(f.library, f.plan + 1, false, [] { return S{}; }));  // another plan
  f.narrowing.stop();
  EXPECT_FALSE(f.narrowing.followed().has_value());
  EXPECT_EQ(f.narrowing.narrowed(), 0u);
  EXPECT_THROW(PlanNarrowing<64>(0), std::invalid_argument);
}

TEST(PlanNarrowing, SetStateRefusesARecordWithoutSuccess) {
  PlanNarrowing<64> narrowing(1);
  std::unordered_map<std::uint64_t, PlanNarrowing<64>::Record> records{{3, {0, bits({1})}}};
  EXPECT_THROW(narrowing.set_state(records, std::nullopt, 0), std::invalid_argument);
  records[3].successes = 2;
  narrowing.set_state(records, PlanNarrowing<64>::Followed{3, 1.5, bits({1})}, 4);
  EXPECT_EQ(narrowing.records().at(3).successes, 2u);
  EXPECT_EQ(narrowing.narrowed(), 4u);
}

TEST(Engine, LastJudgementNamesThePlanTheLastObserveJudged) {
  becca::Engine<64> engine(becca::LearningParams{}, 8);
  const becca::Goal<64> goal({bits({7})});
  const auto plan = engine.library().add(std::vector<S>{bits({2}), bits({3}), bits({7})}).id;
  EXPECT_FALSE(engine.last_judgement().has_value());
  engine.observe(bits({2}), goal);
  engine.follow(plan, 2);
  engine.observe(bits({3}), goal);
  EXPECT_FALSE(engine.last_judgement().has_value());
  EXPECT_EQ(engine.observe(bits({7}), goal), becca::Event::success);
  ASSERT_TRUE(engine.last_judgement().has_value());
  EXPECT_EQ(engine.last_judgement()->plan_id, plan);
  EXPECT_TRUE(engine.last_judgement()->success);
  engine.observe(bits({2}), goal);
  EXPECT_FALSE(engine.last_judgement().has_value());
  engine.follow(plan, 1);
  EXPECT_EQ(engine.observe(bits({4}), goal), becca::Event::failure);
  EXPECT_FALSE(engine.last_judgement()->success);
  engine.observe(bits({4}), goal);
  EXPECT_FALSE(engine.last_judgement().has_value());
}

}  // namespace
