// Saving and loading a whole Agent in C++ (becca/agent/agent_file.hpp): the default agent on the
// arm, saved after K steps or replaced by an agent loaded from a file, then N more steps.
//
//   agent_file_arm --seed S --steps K --then N [--save PATH] [--load PATH]
//
// The world is ArmWorld(S) on subtask A, reset(S); the agent is AgentConfig::learned() with seed
// S (Python: NativeAgent(n_bits, command_mask, Goal(goal_mask), seed=S, preset="learned")). The
// agent steps K times; then --save writes it to PATH, or --load replaces it with the agent of
// PATH (a file saved at step K of the same run, by this program or by Python's
// NativeAgent.save); then N more steps, each printing the command as a line of n_bits 0s and 1s.
// An agent that was saved and loaded prints what the agent that was not would have printed:
// tests/python/agent/test_native_agent_file.py checks it both ways between C++ and Python.
#include "becca/agent/agent_file.hpp"
#include "becca/arm/arm_world.hpp"
#include "becca/arm/reaching_task.hpp"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

std::uint64_t count_of(const std::string& name, const std::string& v) {
  char* end = nullptr;
  if (v.empty() || v[0] == '-') throw std::invalid_argument(name + ": expected an int >= 0, got " + v);
  errno = 0;
  const std::uint64_t n = std::strtoull(v.c_str(), &end, 10);
  if (errno == ERANGE) throw std::invalid_argument(name + ": above 2^64 - 1, got " + v);
  if (*end != '\0') throw std::invalid_argument(name + ": expected an int >= 0, got " + v);
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::uint64_t seed = 0, steps = 0, then = 0;
    std::string save_path, load_path;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      const std::string value = argv[++i];
      if (arg == "--seed") seed = count_of(arg, value);
      else if (arg == "--steps") steps = count_of(arg, value);
      else if (arg == "--then") then = count_of(arg, value);
      else if (arg == "--save") save_path = value;
      else if (arg == "--load") load_path = value;
      else
        throw std::invalid_argument("unknown argument " + arg +
                                    " (usage: agent_file_arm --seed S --steps K --then N [--save PATH] [--load PATH])");
    }
    constexpr std::size_t W = becca::arm::kStateWidth;
    becca::arm::ArmWorld world(seed);
    world.set_task(becca::arm::subtask_a());
    becca::arm::ArmState state = world.reset(seed);
    auto agent = std::make_unique<becca::agent::Agent<W>>(world.n_bits(), world.command_mask(),
                                                          becca::Goal<W>(world.goal_mask()), seed,
                                                          becca::agent::AgentConfig::learned());
    for (std::uint64_t t = 0; t < steps; ++t) state = world.step(agent->step(state));
    if (!save_path.empty()) {
      const std::string by = "agent_file_arm";
      becca::agent::save(*agent, save_path, {{"written_by", std::vector<std::uint8_t>(by.begin(), by.end())}});
    }
    if (!load_path.empty()) {
      agent = becca::agent::load_as<W>(load_path);
      if (agent->steps() != steps)
        throw std::invalid_argument("--load: the file's agent has taken " + std::to_string(agent->steps()) +
                                    " steps, not --steps " + std::to_string(steps));
    }
    std::string line(world.n_bits(), '0');
    for (std::uint64_t t = 0; t < then; ++t) {
      const becca::arm::ArmState command = agent->step(state);
      for (std::size_t b = 0; b < world.n_bits(); ++b) line[b] = command[b] ? '1' : '0';
      std::printf("%s\n", line.c_str());
      state = world.step(command);
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "agent_file_arm: %s\n", error.what());
    return 2;
  }
}
