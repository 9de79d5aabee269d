// Benchmark of the sequence library (becca::SequenceLibrary<256>) at 10^3 .. 10^6 sequences.
//
// Prints, per library size: adds/s while building (median of 3 builds), bytes per stored sequence (heap in use,
// glibc mallinfo2, and the process RSS growth), the median time of one matching query through
// the automatic choice, the linear scan and the inverted index, one plan query (goal-reaching
// only and with include_failures), and reinforcements/s. Each figure is the median of
// --repeats repeats; one repeat runs all --queries query states.
//
// States imitate the arm world's (paper Table I): 246 bits in 15 groups, one bit set per
// group, so 15 bits per state. A stored sequence starts at a state drawn from a pool of
// visited states, either the full state or (like an intersection sequence) a subset of it with
// each bit kept with probability 1/2; its other 1..4 elements are random full states, and about
// a third of the sequences end in the goal ("hand within 4 cm", radial-error bin 0).
//
// Run: build/<dir>/benchmarks/bench_library [--sizes 1000,10000,100000,1000000]
//      [--repeats 21] [--queries 16] [--seed 1]
#include <becca/core/goal.hpp>
#include <becca/core/sequence_library.hpp>
#include <becca/core/state.hpp>

#include "workload.hpp"

#if defined(__GLIBC__)
#include <malloc.h>  // mallinfo2 / malloc_trim: heap in use (glibc >= 2.33)
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using bench::kNBits;
using bench::kPoolSize;
using bench::kRadialErrorGroup;
using bench::Library;
using bench::State;
using bench::W;
using bench::Clock;
using bench::group_start;
using bench::make_workload;
using bench::median_seconds;
using bench::random_full_state;
using bench::Workload;

constexpr std::size_t kBuildRepeats = 3;  // builds per size for the adds/s median

#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
std::size_t heap_in_use() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;  // in use from the arenas + in mmapped chunks
}
void trim_heap() { malloc_trim(0); }
#else
std::size_t heap_in_use() { return 0; }  // no portable heap accounting: the column reads 0
void trim_heap() {}
#endif

std::size_t rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * 4096;
}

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
  std::vector<std::size_t> sizes = {1000, 10000, 100000, 1000000};
  std::size_t repeats = 21, n_queries = 16;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--sizes") sizes = parse_sizes(value);
    else if (key == "--repeats") repeats = std::stoull(value);
    else if (key == "--queries") n_queries = std::stoull(value);
    else if (key == "--seed") seed = std::stoull(value);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  std::printf("command: %s\n", command.c_str());
  std::printf("SequenceLibrary<256>, n_bits 246, 15 one-hot groups (15 bits per state); pool of %zu visited "
              "states; half the first elements thinned to ~half their bits; lengths 2..5; ~30%% reach the "
              "goal. Medians of %zu repeats, each over %zu query states.\n",
              kPoolSize, repeats, n_queries);

  std::mt19937_64 rng(seed);
  std::vector<State> pool;
  for (std::size_t i = 0; i < kPoolSize; ++i) pool.push_back(random_full_state(rng));
  const std::size_t goal_bit = group_start(kRadialErrorGroup);
  State goal_mask;
  goal_mask.set(goal_bit);
  const becca::Goal<W> goal(goal_mask);

  std::printf("%9s %9s %9s %10s %10s %8s %10s %10s %10s %10s %12s\n", "size", "adds/s", "heap B/seq", "RSS B/seq",
              "matches", "match us", "scan us", "index us", "plans us", "plans+f us", "reinforce/s");
  for (const std::size_t size : sizes) {
    Workload w = make_workload(size, n_queries, pool, rng, goal_bit);

    // Adds: the median over kBuildRepeats builds of the whole library from empty (each add
    // hashes the sequence, checks for a duplicate and updates the index). Memory: growth of
    // the heap in use over the last build and of the resident set over the first.
    std::vector<double> build_times;
    double heap_per_seq = 0, rss_per_seq = 0;
    Library lib(becca::LearningParams{}, kNBits);
    for (std::size_t r = 0; r < kBuildRepeats; ++r) {
      lib = Library(becca::LearningParams{}, kNBits);
      trim_heap();
      const std::size_t heap0 = heap_in_use(), rss0 = rss_bytes();
      const auto t0 = Clock::now();
      for (const auto& seq : w.sequences) lib.add(seq);
      build_times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      heap_per_seq = double(heap_in_use() - heap0) / double(lib.size());
      // The first build grows the resident set from scratch; later ones reuse freed pages.
      if (r == 0) rss_per_seq = (double(rss_bytes()) - double(rss0)) / double(lib.size());
    }
    std::sort(build_times.begin(), build_times.end());
    const double build = build_times[build_times.size() / 2];

    // Every strategy must give the same answer; report the mean number of matches.
    std::size_t matches = 0;
    for (const State& q : w.queries) {
      const auto a = lib.matching(q), s = lib.matching_scan(q), x = lib.matching_indexed(q);
      if (a != s || a != x) {
        std::fprintf(stderr, "matching strategies disagree at size %zu\n", size);
        return 1;
      }
      matches += a.size();
    }
    const double per_query = 1e6 / double(n_queries);
    const double t_auto = median_seconds(repeats, [&] {
      for (const State& q : w.queries) g_sink = lib.matching(q).size();
    }) * per_query;
    const double t_scan = median_seconds(repeats, [&] {
      for (const State& q : w.queries) g_sink = lib.matching_scan(q).size();
    }) * per_query;
    const double t_index = median_seconds(repeats, [&] {
      for (const State& q : w.queries) g_sink = lib.matching_indexed(q).size();
    }) * per_query;
    const double t_plans = median_seconds(repeats, [&] {
      for (const State& q : w.queries) g_sink = lib.plans(q, goal).size();
    }) * per_query;
    const double t_plans_f = median_seconds(repeats, [&] {
      for (const State& q : w.queries) g_sink = lib.plans(q, goal, true).size();
    }) * per_query;

    // Reinforcements of random present ids (a hash lookup and two stores each).
    const auto ids = lib.ids();
    std::vector<Library::Id> targets(100000);
    std::uniform_int_distribution<std::size_t> pick(0, ids.size() - 1);
    for (auto& t : targets) t = ids[pick(rng)];
    const double t_reinforce = median_seconds(repeats, [&] {
      for (const auto id : targets) lib.reinforce(id);
    });

    std::printf("%9zu %9.0f %9.0f %10.0f %10.1f %8.2f %10.2f %10.2f %10.2f %10.2f %12.0f\n", size,
                double(size) / build, heap_per_seq, rss_per_seq, double(matches) / double(n_queries), t_auto,
                t_scan, t_index, t_plans, t_plans_f, double(targets.size()) / t_reinforce);
    std::fflush(stdout);
  }
  return 0;
}
