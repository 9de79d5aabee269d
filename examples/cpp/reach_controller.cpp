// A small BECCA loop in C++: the arm World, the S-Learning Engine and a plain planner.
//
// Each iteration the planner asks the engine for plans from the current state to the goal
// ("hand within 4 cm of the target") and follows the strongest, preferring the fewest steps; it
// issues, one movement at a time, the commands stored in the plan's next element. Without a
// plan, or with probability --explore, it babbles: one random command bit. The engine learns
// from every state (observe), as in the paper's Fig. 1. Prints goals reached per block.
//
//   reach_controller [--iterations N] [--seed S] [--explore P] [--block B] [--subtask A|B]
#include "becca/arm/arm_world.hpp"
#include "becca/core/engine.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

namespace {

using becca::arm::ArmState;
using becca::arm::ArmWorld;
using becca::arm::CommandBits;

struct Options {
  long iterations = 2000;
  std::uint64_t seed = 0;
  double explore = 0.1;
  long block = 500;
  char subtask = 'A';
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--iterations") o.iterations = std::atol(value());
    else if (arg == "--seed") o.seed = std::strtoull(value(), nullptr, 10);
    else if (arg == "--explore") o.explore = std::atof(value());
    else if (arg == "--block") o.block = std::atol(value());
    else if (arg == "--subtask") o.subtask = value()[0];
    else if (arg == "--help" || arg == "-h") {
      std::printf("usage: reach_controller [--iterations N] [--seed S] [--explore P] [--block B] [--subtask A|B]\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  if (o.iterations < 1 || o.block < 1) throw std::invalid_argument("--iterations and --block must be >= 1");
  if (o.explore < 0.0 || o.explore > 1.0) throw std::invalid_argument("--explore must be in [0, 1]");
  if (o.subtask != 'A' && o.subtask != 'B') throw std::invalid_argument("--subtask must be A or B");
  return o;
}

CommandBits command_bits_of(const ArmState& s) {
  CommandBits c;
  for (std::size_t i = 0; i < becca::arm::kCommandBits; ++i) c[i] = s[i];
  return c;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options opt = parse(argc, argv);
  ArmWorld world(opt.seed);
  world.set_task(opt.subtask == 'A' ? becca::arm::subtask_a() : becca::arm::subtask_b());
  becca::Engine<256> engine(becca::LearningParams{}, world.n_bits());
  const becca::Goal<256> goal(world.goal_mask());
  std::mt19937_64 rng(opt.seed + 1);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> any_bit(0, becca::arm::kCommandBits - 1);

  ArmState state = world.state();
  engine.observe(state, goal);
  long reached_total = 0, reached_block = 0, planned = 0;
  for (long t = 1; t <= opt.iterations; ++t) {
    CommandBits command;
    if (!engine.following() && coin(rng) >= opt.explore) {
      // Strongest plan, then the one reaching the goal soonest (ids break ties: oldest first).
      const auto plans = engine.plans(goal);
      const becca::Plan<256>* best = nullptr;
      for (const auto& p : plans)
        if (!best || p.weight > best->weight || (p.weight == best->weight && p.steps_to_goal < best->steps_to_goal))
          best = &p;
      if (best) engine.follow(best->id, best->steps_to_goal);
    }
    if (const auto& e = engine.expectation()) {
      command = command_bits_of(e->plan[e->elapsed() + 1]);  // the plan's next command
      ++planned;
    } else {
      command.set(any_bit(rng));  // babble
    }
    state = world.step(command);
    engine.observe(state, goal);
    if (world.info().reached) {
      ++reached_total;
      ++reached_block;
    }
    if (t % opt.block == 0 || t == opt.iterations) {
      std::printf("iterations %6ld  goals reached in block %4ld  total %5ld  library %zu sequences\n", t,
                  reached_block, reached_total, engine.library().size());
      reached_block = 0;
    }
  }
  std::printf("goals reached: %ld in %ld iterations (%ld planned movements)\n", reached_total, opt.iterations,
              planned);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "reach_controller: %s\n", e.what());
  return 2;
}
