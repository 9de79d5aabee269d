// Replays recorded queries against a saved library: the chain searches (SequenceLibrary::chains)
// and the Planner's plan queries (SequenceLibrary::plans with failures + choose_plan, what
// Engine::plan_choice does) an agent made, timed one by one.
//
// Input: a library file (SequenceLibrary.save / Agent's engine.library.save) and a query file
// of text lines:
//   N <n_bits>
//   M <command-mask bits>              (space-separated bit indices)
//   C <state bits> ; <goal mask bits> [| <goal mask bits> ...]   a chain search
//   P <state bits> ; <goal mask bits> [| ...]                    a plan query
// benchmarks/capture_queries.py writes both from a run of the default agent.
//
// Printed: per kind, the number of queries, mean / median / p99 / max time per query (us),
// best of --repeats passes per query, and a checksum of the results (chain ids and order; plan
// choices), so two builds can be compared for identical results.
//
// A replay asks its queries back to back, so the library's memory stays in the caches; in an
// agent's loop the Python code between two queries evicts much of it. --evict KB writes a
// buffer of KB kilobytes before every timed pass (outside the timing), so each query starts
// with cold caches, as in the loop (e.g. --evict 4096 with --repeats 1).
//
// Run: build/<dir>/benchmarks/bench_chain_replay LIBRARY QUERIES [--repeats 3] [--max-hops 3]
//      [--node-budget 2000] [--max-chains 8] [--work-budget 0] [--evict 0]
#include <becca/core/chain_search.hpp>
#include <becca/core/goal.hpp>
#include <becca/core/persistence.hpp>
#include <becca/core/plan_choice.hpp>
#include <becca/core/sequence_library.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Query {
  char kind;
  std::vector<std::size_t> state;
  std::vector<std::vector<std::size_t>> goal;
};

std::vector<std::size_t> parse_bits(const std::string& text) {
  std::vector<std::size_t> out;
  std::stringstream ss(text);
  std::size_t b;
  while (ss >> b) out.push_back(b);
  return out;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return h;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size() - 1) + 0.5));
  return v[i];
}

template <std::size_t W>
int run(const std::string& library_path, std::size_t n_bits, const std::vector<std::size_t>& mask_bits,
        const std::vector<Query>& queries, std::size_t repeats, const becca::ChainLimits& limits,
        std::size_t evict_kb) {
  using State = becca::State<W>;
  const auto lib = becca::load_library<W>(library_path);
  auto make = [](const std::vector<std::size_t>& bits) {
    State s;
    for (const std::size_t b : bits) s.set(b);
    return s;
  };
  const State mask = make(mask_bits);
  becca::PlanWeighing weighing;
  for (std::size_t k = 0; k <= lib.params().max_length; ++k) weighing.discount_power.push_back(1.0 / double(k + 1));
  std::vector<double> chain_us, plan_us;
  std::uint64_t chain_sum = 0, plan_sum = 0;
  std::size_t expanded = 0, exhausted = 0, found = 0, scanned = 0, generated = 0, work = 0, reads = 0, plan_matches = 0;
  std::vector<double> chain_work;
  std::vector<std::uint64_t> evict(evict_kb * 1024 / sizeof(std::uint64_t));
  volatile std::uint64_t* const evict_words = evict.data();  // volatile: the writes are kept
  std::uint64_t evict_count = 0;
  for (const Query& q : queries) {
    const State state = make(q.state);
    std::vector<State> masks;
    for (const auto& m : q.goal) masks.push_back(make(m));
    const becca::Goal<W> goal(masks);
    double best = 1e300;
    for (std::size_t r = 0; r < repeats; ++r) {
      for (std::size_t k = 0; k < evict.size(); ++k) evict_words[k] = evict_count++;
      const auto t0 = Clock::now();
      if (q.kind == 'C') {
        becca::ChainSearchStats stats;
        const auto chains = lib.chains(state, goal, limits, &stats);
        best = std::min(best, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (r == 0) {
          expanded += stats.expanded;
          scanned += stats.scanned;
          generated += stats.generated;
          work += stats.work;
          reads += stats.query_reads;
          chain_work.push_back(double(stats.work));
          exhausted += stats.budget_exhausted;
          found += chains.size();
          for (const auto& c : chains) {
            chain_sum = mix(chain_sum, c.steps_to_goal);
            for (const auto id : c.ids) chain_sum = mix(chain_sum, id);
          }
          chain_sum = mix(chain_sum, 0xC4A1);
        }
      } else {
        const auto choice = becca::choose_plan(lib, state, goal, mask, weighing);
        best = std::min(best, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (r == 0) {
          plan_sum = mix(plan_sum, choice.matches);
          plan_matches += choice.matches;
          plan_sum = mix(plan_sum, choice.chosen ? choice.id + 1 : 0);
        }
      }
    }
    (q.kind == 'C' ? chain_us : plan_us).push_back(best);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (const double x : v) s += x;
    return v.empty() ? 0.0 : s / double(v.size());
  };
  std::printf("library %zu sequences, n_bits %zu (W %zu); limits max_hops %zu node_budget %zu max_chains %zu "
              "work_budget %zu; evict %zu KB before each pass\n",
              lib.size(), n_bits, W, limits.max_hops, limits.node_budget, limits.max_chains, limits.work_budget,
              evict_kb);
  std::printf("%8s %8s %10s %10s %10s %10s %18s\n", "kind", "queries", "mean us", "median us", "p99 us", "max us",
              "checksum");
  std::printf("%8s %8zu %10.1f %10.1f %10.1f %10.1f %18llx\n", "chains", chain_us.size(), mean(chain_us),
              percentile(chain_us, 0.5), percentile(chain_us, 0.99),
              chain_us.empty() ? 0.0 : *std::max_element(chain_us.begin(), chain_us.end()),
              static_cast<unsigned long long>(chain_sum));
  std::printf("%8s %8zu %10.1f %10.1f %10.1f %10.1f %18llx\n", "plans", plan_us.size(), mean(plan_us),
              percentile(plan_us, 0.5), percentile(plan_us, 0.99),
              plan_us.empty() ? 0.0 : *std::max_element(plan_us.begin(), plan_us.end()),
              static_cast<unsigned long long>(plan_sum));
  if (!plan_us.empty()) std::printf("plans: mean matching sequences %.1f\n", double(plan_matches) / double(plan_us.size()));
  if (!chain_us.empty())
    std::printf("chains: mean expanded %.1f, partial chains generated %.0f, matches scanned %.0f, budget hit %.0f%%, "
                "mean chains found %.2f\n",
                double(expanded) / double(chain_us.size()), double(generated) / double(chain_us.size()),
                double(scanned) / double(chain_us.size()), 100.0 * double(exhausted) / double(chain_us.size()),
                double(found) / double(chain_us.size()));
  if (!chain_us.empty())
    std::printf("chains: query reads mean %.0f; work units mean %.0f, median %.0f, p99 %.0f, max %.0f\n",
                double(reads) / double(chain_us.size()), double(work) / double(chain_us.size()),
                percentile(chain_work, 0.5), percentile(chain_work, 0.99),
                *std::max_element(chain_work.begin(), chain_work.end()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s LIBRARY QUERIES [--repeats N] [--max-hops N] [--node-budget N] [--max-chains N] "
                 "[--work-budget N] [--evict KB]\n",
                 argv[0]);
    return 2;
  }
  std::size_t repeats = 3, evict_kb = 0;
  becca::ChainLimits limits;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::size_t value = std::stoull(argv[i + 1]);
    if (key == "--repeats") repeats = value;
    else if (key == "--max-hops") limits.max_hops = value;
    else if (key == "--node-budget") limits.node_budget = value;
    else if (key == "--max-chains") limits.max_chains = value;
    else if (key == "--work-budget") limits.work_budget = value;
    else if (key == "--evict") evict_kb = value;
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::ifstream in(argv[2]);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", argv[2]);
    return 2;
  }
  std::size_t n_bits = 0;
  std::vector<std::size_t> mask;
  std::vector<Query> queries;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const char kind = line[0];
    const std::string body = line.substr(1);
    if (kind == 'N') {
      n_bits = std::stoull(body);
    } else if (kind == 'M') {
      mask = parse_bits(body);
    } else if (kind == 'C' || kind == 'P') {
      Query q;
      q.kind = kind;
      const std::size_t semi = body.find(';');
      q.state = parse_bits(body.substr(0, semi));
      std::stringstream goals(body.substr(semi + 1));
      std::string part;
      while (std::getline(goals, part, '|')) q.goal.push_back(parse_bits(part));
      queries.push_back(std::move(q));
    }
  }
  if (n_bits <= 64) return run<64>(argv[1], n_bits, mask, queries, repeats, limits, evict_kb);
  if (n_bits <= 256) return run<256>(argv[1], n_bits, mask, queries, repeats, limits, evict_kb);
  return run<1024>(argv[1], n_bits, mask, queries, repeats, limits, evict_kb);
}
