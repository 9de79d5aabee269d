// becca::agent::ExplorationSchedule against the Python ExplorationSchedule (planner.py): the
// values below were printed by Python (float.hex() of ExplorationSchedule(start, end,
// half_life)(step)); tests/python/test_exploration_schedule.py compares many more steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "becca/agent/exploration_schedule.hpp"

namespace {

using becca::agent::ExplorationSchedule;

constexpr std::uint64_t kSteps[] = {0, 1, 2000, 12345, 1000000, (std::uint64_t{1} << 53) + 1};

void expect_values(const ExplorationSchedule& schedule, const double (&expected)[6]) {
  for (int i = 0; i < 6; ++i) EXPECT_EQ(schedule(kSteps[i]), expected[i]) << schedule.repr() << " at step " << kSteps[i];
}

TEST(ExplorationSchedule, DefaultsArePythons) {
  const ExplorationSchedule schedule;
  EXPECT_EQ(schedule.repr(), "ExplorationSchedule(start=0.3, end=0.05, half_life=2000.0)");
  expect_values(schedule, {0x1.3333333333333p-2, 0x1.331c7daae0238p-2, 0x1.6666666666666p-3, 0x1.b5fe6478b49c5p-5,
                           0x1.999999999999ap-5, 0x1.999999999999ap-5});
}

TEST(ExplorationSchedule, TheLearnedPresetsScheduleFallsToZero) {
  expect_values(ExplorationSchedule{0.3, 0.0, 2000.0}, {0x1.3333333333333p-2, 0x1.3317f2f602b9fp-2, 0x1.3333333333333p-3,
                                                        0x1.1094685dd019ap-8, 0x1.3333333333333p-502, 0.0});
}

TEST(ExplorationSchedule, HalvesTheDistanceToEndEveryHalfLife) {
  expect_values(ExplorationSchedule{1.0, 0.0, 1.0}, {1.0, 0.5, 0.0, 0.0, 0.0, 0.0});
  expect_values(ExplorationSchedule{0.0, 1.0, 0.5}, {0.0, 0.75, 1.0, 1.0, 1.0, 1.0});  // rising is allowed
}

TEST(ExplorationSchedule, AConstantScheduleIsItsValueAtEveryStep) {
  const ExplorationSchedule schedule = ExplorationSchedule::constant(0.2);
  EXPECT_EQ(schedule.repr(), "ExplorationSchedule(start=0.2, end=0.2, half_life=1.0)");
  expect_values(schedule, {0.2, 0.2, 0.2, 0.2, 0.2, 0.2});
}

TEST(ExplorationSchedule, ValidateNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    ExplorationSchedule schedule;
    const char* message;
  } bad[] = {
      {{-0.1, 0.05, 2000.0}, "ExplorationSchedule.start: expected a probability in [0, 1], got -0.1"},
      {{nan, 0.05, 2000.0}, "ExplorationSchedule.start: expected a probability in [0, 1], got nan"},
      {{0.3, 1.5, 2000.0}, "ExplorationSchedule.end: expected a probability in [0, 1], got 1.5"},
      {{0.3, 0.05, 0.0}, "ExplorationSchedule.half_life: expected a finite number of steps > 0, got 0.0"},
      {{0.3, 0.05, inf}, "ExplorationSchedule.half_life: expected a finite number of steps > 0, got inf"},
      {{0.3, 0.05, nan}, "ExplorationSchedule.half_life: expected a finite number of steps > 0, got nan"},
  };
  for (const auto& case_ : bad) {
    try {
      case_.schedule.validate();
      ADD_FAILURE() << "accepted " << case_.schedule.repr();
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), case_.message);
    }
  }
  EXPECT_NO_THROW(ExplorationSchedule{}.validate());
  EXPECT_NO_THROW((ExplorationSchedule{0.0, 1.0, 1e-300}.validate()));
}

TEST(ExplorationSchedule, ReprWritesNumbersAsPythonDoes) {
  // Python: repr(x) for each x
  const struct {
    double value;
    const char* text;
  } cases[] = {{1e-05, "1e-05"}, {0.0001, "0.0001"}, {1e15, "1000000000000000.0"}, {1e16, "1e+16"},
               {123456789012345678.0, "1.2345678901234568e+17"}, {1.5e-300, "1.5e-300"},
               {0.1 + 0.2, "0.30000000000000004"}, {12345.678, "12345.678"}, {5e-324, "5e-324"}, {1e22, "1e+22"}};
  for (const auto& c : cases) {
    EXPECT_EQ((ExplorationSchedule{0.5, 0.5, c.value}.repr()),
              std::string("ExplorationSchedule(start=0.5, end=0.5, half_life=") + c.text + ")");
  }
}

}  // namespace
