// Benchmark of chained plans (SequenceLibrary<256>::chains) and of continual recording.
//
// Chains: libraries of 10^3 .. 10^5 sequences built with bench_library's workload
// (workload.hpp), in two variants:
//   random-rest  exactly bench_library's: elements 1.. are random full states, so junctions
//                are states never visited and chains beyond one hop are rare;
//   visited-rest elements 1.. are visited states of the same pool, so sequences end where
//                others begin and multi-hop chains abound (the harder case for the search).
// For each size, variant and hop limit (1, 2, 3), the median over --repeats of the mean time
// of one chains() query (node_budget 2000, max_chains 8) over --queries query states drawn
// from the pool; also the mean expansions, chains found, and how often the budget stopped
// the search.
//
// Recording: an Engine<256> fed a stream of --steps states drawn from a small set of visited
// states (--stream-pool), so windows recur; time per observe with recording off and on
// (threshold 2, capacity 4096, lengths 2..5), and on over a view (recorder.hpp), the library
// size and recorded count.
//
// Run: build/<dir>/benchmarks/bench_chains [--sizes 1000,10000,100000] [--repeats 11]
//      [--queries 64] [--steps 200000] [--stream-pool 64] [--seed 1]
#include <becca/core/chain_search.hpp>
#include <becca/core/engine.hpp>
#include <becca/core/goal.hpp>
#include <becca/core/recorder.hpp>
#include <becca/core/sequence_library.hpp>

#include "workload.hpp"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using bench::Clock;
using bench::kNBits;
using bench::kPoolSize;
using bench::Library;
using bench::State;
using bench::W;

std::vector<std::size_t> parse_sizes(const std::string& text) {
  std::vector<std::size_t> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stoull(item));
  return out;
}

volatile std::size_t g_sink;  // keeps results observable so no query is optimised away

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes = {1000, 10000, 100000};
  std::size_t repeats = 11, n_queries = 64, steps = 200000, stream_pool = 64;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--sizes") sizes = parse_sizes(value);
    else if (key == "--repeats") repeats = std::stoull(value);
    else if (key == "--queries") n_queries = std::stoull(value);
    else if (key == "--steps") steps = std::stoull(value);
    else if (key == "--stream-pool") stream_pool = std::stoull(value);
    else if (key == "--seed") seed = std::stoull(value);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  std::printf("command: %s\n", command.c_str());
  std::printf("chains(): SequenceLibrary<256>, bench_library workload (pool of %zu visited states); node_budget "
              "2000, max_chains 8; medians of %zu repeats of the mean over %zu query states.\n",
              kPoolSize, repeats, n_queries);

  std::mt19937_64 rng(seed);
  std::vector<State> pool;
  for (std::size_t i = 0; i < kPoolSize; ++i) pool.push_back(bench::random_full_state(rng));
  const std::size_t goal_bit = bench::group_start(bench::kRadialErrorGroup);
  State goal_mask;
  goal_mask.set(goal_bit);
  const becca::Goal<W> goal(goal_mask);
  // Two bits of one one-hot group are never set together: no chain reaches this goal, so the
  // search runs until the budget or the frontier is exhausted (the worst case).
  State unreachable_mask = goal_mask;
  unreachable_mask.set(goal_bit + 1);
  const becca::Goal<W> unreachable(unreachable_mask);

  std::printf("%13s %9s %5s %10s %10s %10s %10s %10s %12s %12s\n", "variant", "size", "hops", "query us", "expanded",
              "chains", "budget hit", "plans us", "no-goal us", "no-goal exp");
  for (const bool rest_from_pool : {false, true}) {
    for (const std::size_t size : sizes) {
      const bench::Workload w = bench::make_workload(size, n_queries, pool, rng, goal_bit, rest_from_pool);
      Library lib(becca::LearningParams{}, kNBits);
      for (const auto& seq : w.sequences) lib.add(seq);
      const double per_query = 1e6 / double(w.queries.size());
      const double t_plans = bench::median_seconds(repeats, [&] {
        for (const State& q : w.queries) g_sink = lib.plans(q, goal).size();
      }) * per_query;
      for (const std::size_t hops : {1u, 2u, 3u}) {
        becca::ChainLimits limits;
        limits.max_hops = hops;
        std::size_t expanded = 0, found = 0, exhausted = 0;
        for (const State& q : w.queries) {
          becca::ChainSearchStats stats;
          found += lib.chains(q, goal, limits, &stats).size();
          expanded += stats.expanded;
          exhausted += stats.budget_exhausted ? 1 : 0;
        }
        const double t = bench::median_seconds(repeats, [&] {
          for (const State& q : w.queries) g_sink = lib.chains(q, goal, limits).size();
        }) * per_query;
        std::size_t worst_expanded = 0;
        for (const State& q : w.queries) {
          becca::ChainSearchStats stats;
          g_sink = lib.chains(q, unreachable, limits, &stats).size();
          worst_expanded += stats.expanded;
        }
        const double t_worst = bench::median_seconds(std::max<std::size_t>(3, repeats / 3), [&] {
          for (const State& q : w.queries) g_sink = lib.chains(q, unreachable, limits).size();
        }) * per_query;
        const double n = double(w.queries.size());
        std::printf("%13s %9zu %5zu %10.2f %10.1f %10.2f %9.0f%% %10.2f %12.1f %12.1f\n",
                    rest_from_pool ? "visited-rest" : "random-rest", size, hops, t, double(expanded) / n,
                    double(found) / n, 100.0 * double(exhausted) / n, t_plans, t_worst, double(worst_expanded) / n);
        std::fflush(stdout);
      }
    }
  }

  // Recording cost per step.
  std::printf("\nrecording: Engine<256>, max_length 5, stream of %zu states drawn uniformly from %zu visited "
              "states (no goal); threshold 2, candidate_capacity 4096, forget_after 0; median of %zu runs.\n",
              steps, stream_pool, std::max<std::size_t>(3, repeats / 3));
  std::vector<State> stream;
  stream.reserve(steps);
  std::uniform_int_distribution<std::size_t> pick(0, std::min(stream_pool, pool.size()) - 1);
  for (std::size_t i = 0; i < steps; ++i) stream.push_back(pool[pick(rng)]);
  std::printf("%10s %12s %12s %12s %12s\n", "recording", "ns/step", "library", "recorded", "candidates");
  // "view": recording over a view (recorder.hpp), the first element keeping bits 0..127 and
  // the others bits 0..135 (the shape of an Agent record_view plus command bits).
  State view_first, view_rest;
  for (std::size_t i = 0; i < 136 && i < kNBits; ++i) (i < 128 ? view_first : view_rest).set(i);
  view_rest |= view_first;
  for (const char* mode : {"off", "on", "view"}) {
    becca::RecordingParams r;
    r.enabled = std::string(mode) != "off";
    std::size_t library_size = 0, recorded = 0, candidates = 0;
    const double t = bench::median_seconds(std::max<std::size_t>(3, repeats / 3), [&] {
      becca::Engine<W> engine(becca::LearningParams{}, kNBits, r);
      if (std::string(mode) == "view") engine.set_recording_view(view_first, view_rest);
      for (const State& s : stream) engine.observe(s);
      library_size = engine.library().size();
      recorded = engine.recorded();
      candidates = engine.recorder().candidate_count();
    });
    std::printf("%10s %12.0f %12zu %12zu %12zu\n", mode, 1e9 * t / double(steps), library_size,
                recorded, candidates);
  }
  return 0;
}
