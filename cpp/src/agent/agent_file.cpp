// The agent file, version 2 (agent_file.hpp; the layout: docs/file-formats.md, "Agent files").
// Fields are written in one fixed order by Writer and read back in the same order by Reader;
// each count is bounded by the bytes left and by a cap of its own before anything is allocated
// for it, and what is allocated is charged to a budget proportional to the file's size.
#include "becca/agent/agent_file.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <new>
#include <set>
#include <system_error>
#include <string>
#include <utility>

#include "becca/core/checksum.hpp"
#include "becca/core/persistence.hpp"

namespace becca::agent {

namespace {

[[noreturn]] void bad(const std::string& message) { throw AgentFileError("agent file: " + message); }

constexpr std::uint8_t kNone = 0xFF;  // an absent optional enum (event, decision kind, flag)

// Caps of the counts read (each also bounded by the bytes left and charged to the budget).
constexpr std::size_t kMaxGoalMasks = 65536;       // masks of a goal, a hazard or a sub-goal
constexpr std::size_t kMaxCommandRows = 65536;     // rows of the action set
constexpr std::size_t kMaxChainIds = 65536;        // ids of a chain (restore bounds them by max_hops)
constexpr std::size_t kMaxNoChainEntries = 65536;  // the Planner's cached empty searches
constexpr std::size_t kMaxLearnedGoals = 256;      // the learned projection's goals
// The allocation budget of a read: 8 times the file's size plus 4 MiB. (A State<W> is 8 bytes a
// row at W = 64 for up to 8 bytes in the file; W = 256 and 1024 hold more than 64 and 256 bits
// when chosen by n_bits, so fewer bytes a bit. A W = 1024 agent of a few bits with a large
// Planner cache can exceed it.)
constexpr std::size_t kBudgetFactor = 8;
constexpr std::size_t kBudgetBase = std::size_t{4} << 20;

// Whether `s` is well-formed UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t extra = 0;
    std::uint32_t cp = 0, min = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07, min = 0x10000;
    } else {
      return false;
    }
    if (n - i - 1 < extra) return false;
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += extra + 1;
  }
  return true;
}

// --- Writing -----------------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::size_t n_bits) : n_bits_(n_bits) {}

  void u8(std::uint8_t v) { out_.u8(v); }
  void flag(bool v) { out_.u8(v ? 1 : 0); }
  void u32(std::uint32_t v) { out_.u32(v); }
  void u64(std::uint64_t v) { out_.u64(v); }
  void i64(std::int64_t v) { out_.u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { out_.f64(v); }
  void count(std::size_t n) { out_.u64(n); }
  void raw(const std::uint8_t* p, std::size_t n) {
    if (n > 0) out_.raw(reinterpret_cast<const char*>(p), n);
  }
  void opt_u64(const std::optional<std::uint64_t>& v) {
    flag(v.has_value());
    if (v) u64(*v);
  }

  // n_bits bits in (n_bits + 7) / 8 bytes, bit i in byte i / 8 at bit i % 8.
  template <std::size_t W>
  void bits(const State<W>& s) {
    for (std::size_t j = 0; j < (n_bits_ + 7) / 8; ++j) {
      std::uint8_t byte = 0;
      for (std::size_t k = 0; k < 8 && 8 * j + k < n_bits_; ++k)
        if (s[8 * j + k]) byte |= static_cast<std::uint8_t>(1u << k);
      u8(byte);
    }
  }
  void bits(const Bits& b) {
    State<1024> s;
    for (std::size_t i = 0; i < b.size() && i < n_bits_; ++i) s[i] = b[i];
    bits<1024>(s);
  }
  void opt_bits(const std::optional<Bits>& b) {
    flag(b.has_value());
    if (b) bits(*b);
  }
  template <std::size_t W>
  void goal(const std::optional<Goal<W>>& g) {
    flag(g.has_value());
    if (!g) return;
    count(g->masks().size());
    for (const State<W>& m : g->masks()) bits<W>(m);
  }
  void bool_vector(const std::vector<bool>& v) {
    count(v.size());
    for (const bool b : v) flag(b);
  }
  template <class T>
  void array(const SavedArray<T>& a) {
    u8(static_cast<std::uint8_t>(a.shape.size()));
    for (const std::size_t d : a.shape) count(d);
    count(a.values.size());
    for (const T& v : a.values) value(v);
  }

  std::vector<std::uint8_t> finish_body() { return out_.finish(); }

 private:
  void value(bool v) { flag(v); }
  void value(std::uint8_t v) { u8(v); }
  void value(std::int64_t v) { i64(v); }
  void value(std::uint64_t v) { u64(v); }

  std::size_t n_bits_;
  becca::detail::ByteWriter out_;
};

void write_config(Writer& w, const AgentConfig& c) {
  const LearningParams& e = c.engine;
  w.count(e.max_length);
  w.f64(e.initial_weight);
  w.f64(e.reinforce_amount);
  w.f64(e.weaken_factor);
  w.f64(e.drop_threshold);
  w.count(e.capacity);
  const RecordingParams& r = c.recording;
  w.flag(r.enabled);
  w.count(r.recurrence_threshold);
  w.count(r.candidate_capacity);
  w.u64(r.forget_after);
  w.count(r.max_window);
  const PlannerConfig& p = c.planner;
  // (not in the layout of version 2: an agent with it set is refused rather than saved without it)
  if (p.hazard_goal_explore_horizon != 0)
    throw std::invalid_argument("planner.hazard_goal_explore_horizon: not stored by agent file version 2; "
                                "only agents with the default 0 can be saved");
  w.f64(p.exploration.start);
  w.f64(p.exploration.end);
  w.f64(p.exploration.half_life);
  w.f64(p.discount);
  w.f64(p.failure_weight);
  w.count(p.discount_power.size());
  for (const double v : p.discount_power) w.f64(v);
  w.f64(p.min_score);
  w.flag(p.chains);
  w.count(p.max_hops);
  w.count(p.node_budget);
  w.count(p.max_chains);
  w.count(p.work_budget);
  w.flag(p.replan);
  w.flag(p.chain_cache);
  w.u64(p.chain_backoff);
  w.u64(p.chain_interval);
  w.f64(p.hazard_weight);
  w.flag(p.hazard_explore_with_goal);
  w.flag(c.learned_context.has_value());
  if (c.learned_context) {
    const LearnedContextConfig& l = *c.learned_context;
    w.f64(l.min_frequency);
    w.f64(l.min_recurrence);
    w.f64(l.min_lift);
    w.flag(l.by_lift);
    w.flag(l.tails_on_success);
    w.flag(l.erase_loops);
    w.f64(l.max_frequency);
    w.flag(l.per_goal);
    w.i64(l.narrow_after);
    w.flag(l.narrow_slow);
  }
  w.opt_bits(c.learned_within);
  w.flag(c.coarse_record_view.has_value());
  if (c.coarse_record_view) {
    const CoarseRecordViewConfig& v = *c.coarse_record_view;
    w.i64(v.min_support);
    w.f64(v.max_frequency);
    w.i64(v.first_update);
    w.flag(v.require_cover);
    w.flag(v.only_if_refined);
  }
  w.flag(c.goal_replay.has_value());
  if (c.goal_replay) {
    const GoalReplayConfig& g = *c.goal_replay;
    w.i64(g.history);
    w.i64(g.node_budget);
    w.flag(g.set_view);
    w.flag(g.hold_view);
    w.flag(g.scoped);
  }
  w.opt_bits(c.context_mask);
  w.opt_bits(c.record_view);
  w.opt_bits(c.observation_mask);
  w.count(c.commands.size());
  for (const Bits& row : c.commands) w.bits(row);
}

template <std::size_t W>
void write_saved(Writer& w, const AgentSaved<W>& s) {
  w.u64(s.steps);
  w.u64(s.projections_added);
  w.u8(s.last_event ? static_cast<std::uint8_t>(*s.last_event) : kNone);
  w.flag(s.decision.has_value());
  if (s.decision) {
    const Decision<W>& d = *s.decision;
    w.bits<W>(d.command);
    w.u8(static_cast<std::uint8_t>(d.kind));
    w.opt_u64(d.plan);
    w.opt_u64(d.steps_to_goal ? std::optional<std::uint64_t>(*d.steps_to_goal) : std::nullopt);
    w.goal<W>(d.subgoal);
    w.count(d.chain.size());
    for (const std::uint64_t id : d.chain) w.u64(id);
    w.flag(d.cancel);
    w.opt_u64(d.action_index ? std::optional<std::uint64_t>(*d.action_index) : std::nullopt);
  }
  w.u64(high_half(s.rng.state));
  w.u64(low_half(s.rng.state));
  w.u64(high_half(s.rng.inc));
  w.u64(low_half(s.rng.inc));
  w.flag(s.rng.has_uint32);
  w.u32(s.rng.uinteger);
  const PlannerState& p = s.planner;
  w.u64(p.steps);
  w.u8(p.last_decision ? static_cast<std::uint8_t>(*p.last_decision) : kNone);
  w.opt_u64(p.last_plan_id);
  w.count(p.chain_rest.size());
  for (const std::uint64_t id : p.chain_rest) w.u64(id);
  w.count(p.chain_final_steps);
  w.u64(p.chains_started);
  w.u64(p.junctions_reached);
  w.u64(p.follow_steps);
  w.u64(p.replans);
  w.u64(p.empty_searches);
  w.u64(p.skip_searches);
  w.u64(p.next_search);
  w.goal<W>(s.subgoal);
  const PlannerCaches<W>& c = s.planner_caches;
  w.flag(c.bound);
  w.count(c.cache_limit);
  w.count(c.sequences.size());
  for (const auto& [id, sequence] : c.sequences) {
    w.u64(id);
    w.count(sequence.size());
    for (const State<W>& st : sequence) w.bits<W>(st);
  }
  w.count(c.no_chain.size());
  for (const auto& [state, size] : c.no_chain) {
    w.bits<W>(state);
    w.count(size);
  }
  w.flag(s.bit_statistics.has_value());
  if (s.bit_statistics) {
    const BitStatisticsState& b = *s.bit_statistics;
    w.i64(b.n_bits);
    w.i64(b.states);
    w.i64(b.goal_states);
    w.array(b.counts);
    w.array(b.goal_counts);
    const bool intervals = b.intervals && b.interval_counts && b.throughout_counts && b.interval_states &&
                           b.interval_any && b.interval_all;
    w.flag(intervals);
    if (intervals) {
      w.i64(*b.intervals);
      w.array(*b.interval_counts);
      w.array(*b.throughout_counts);
      w.i64(*b.interval_states);
      w.bool_vector(*b.interval_any);
      w.bool_vector(*b.interval_all);
    }
  }
  w.flag(s.learned_projection.has_value());
  if (s.learned_projection) {
    const LearnedProjectionState& l = *s.learned_projection;
    w.count(l.goals.size());
    for (const auto& g : l.goals) {
      w.array(g.masks);
      w.i64(g.goal_states);
      w.array(g.goal_counts);
    }
    w.flag(l.narrowing.has_value());
    if (l.narrowing) {
      const auto& n = *l.narrowing;
      w.array(n.plans);
      w.array(n.successes);
      w.array(n.starts);
      w.flag(n.followed.has_value());
      if (n.followed) {
        w.i64(n.followed->plan);
        w.f64(n.followed->weight);
        w.array(n.followed->state);
      }
      w.i64(n.narrowed);
    }
  }
  w.flag(s.co_activation.has_value());
  if (s.co_activation) {
    w.i64(s.co_activation->n_bits);
    w.i64(s.co_activation->states);
    w.array(s.co_activation->pairs);
  }
  w.flag(s.goal_replay.has_value());
  if (s.goal_replay) {
    const GoalReplayState& g = *s.goal_replay;
    w.i64(g.seen);
    w.array(g.states);
    w.array(g.starts);
    w.flag(g.next_starts);
    w.flag(g.view.has_value());
    if (g.view) w.bool_vector(*g.view);
    w.flag(g.coarse_held);
    w.count(g.reached.size());
    for (const auto& a : g.reached) w.array(a);
    w.u8(g.goal_reached ? static_cast<std::uint8_t>(*g.goal_reached) : kNone);
  }
  w.flag(s.coarse_held);
  w.count(s.engine.size());
  w.raw(s.engine.data(), s.engine.size());
}

// --- Reading -----------------------------------------------------------------------------

class Reader {
 public:
  // `budget`: the bytes the whole read may allocate (in the structures it fills).
  Reader(const std::uint8_t* data, std::size_t size, std::size_t n_bits, std::size_t budget)
      : in_(data, size), n_bits_(n_bits), budget_(budget) {}

  // Charges `items` allocations of `item_bytes` each to the budget (before they are made).
  void charge(const char* what, std::size_t items, std::size_t item_bytes) {
    if (item_bytes == 0) item_bytes = 1;
    if (items > budget_ / item_bytes)
      bad(std::string(what) + ": the file needs more memory than its size allows (an allocation budget of " +
          std::to_string(initial_budget_) + " bytes, 8 times the file's size plus 4 MiB)");
    budget_ -= items * item_bytes;
  }
  // A count as count(), at most `cap` (named in the message), charged at `item_alloc` bytes each.
  std::size_t capped(const char* what, std::size_t item_bytes, std::size_t cap, std::size_t item_alloc) {
    const std::size_t n = count(what, item_bytes);
    if (n > cap) bad(std::string(what) + ": a count of " + std::to_string(n) + " (at most " + std::to_string(cap) + ")");
    charge(what, n, item_alloc);
    return n;
  }

  std::size_t remaining() const { return in_.remaining(); }
  std::uint8_t u8(const char* what) { return in_.u8(what); }
  bool flag(const char* what) {
    const std::uint8_t v = in_.u8(what);
    if (v > 1) bad(std::string(what) + ": a flag must be 0 or 1, got " + std::to_string(v));
    return v == 1;
  }
  std::uint32_t u32(const char* what) { return in_.u32(what); }
  std::uint64_t u64(const char* what) { return in_.u64(what); }
  std::int64_t i64(const char* what) { return static_cast<std::int64_t>(in_.u64(what)); }
  double f64(const char* what) { return in_.f64(what); }
  // A size_t field (a parameter, not a count of what follows).
  std::size_t size(const char* what) {
    const std::uint64_t v = in_.u64(what);
    if (v > std::numeric_limits<std::size_t>::max()) bad(std::string(what) + ": too large");
    return static_cast<std::size_t>(v);
  }
  // A count of items that follow, each at least `item_bytes` bytes: at most what is left.
  std::size_t count(const char* what, std::size_t item_bytes) {
    const std::uint64_t n = in_.u64(what);
    if (item_bytes == 0) item_bytes = 1;
    if (n > remaining() / item_bytes)
      bad(std::string(what) + ": a count of " + std::to_string(n) + " exceeds the " + std::to_string(remaining()) +
          " bytes left");
    return static_cast<std::size_t>(n);
  }
  std::optional<std::uint64_t> opt_u64(const char* what) {
    if (!flag(what)) return std::nullopt;
    return u64(what);
  }
  void raw(std::uint8_t* out, std::size_t n, const char* what) {
    if (n > 0) in_.bytes(out, n, what);  // (an empty vector's data() may be null: no memcpy then)
  }

  std::size_t row_bytes() const { return (n_bits_ + 7) / 8; }

  template <std::size_t W>
  State<W> bits(const char* what) {
    State<W> s;
    for (std::size_t j = 0; j < row_bytes(); ++j) {
      const std::uint8_t byte = u8(what);
      for (std::size_t k = 0; k < 8; ++k) {
        if (!(byte & (1u << k))) continue;
        if (8 * j + k >= n_bits_) bad(std::string(what) + ": a bit set at or above n_bits = " + std::to_string(n_bits_));
        s.set(8 * j + k);
      }
    }
    return s;
  }
  Bits bit_list(const char* what) {
    const State<1024> s = bits<1024>(what);
    Bits b(n_bits_);
    for (std::size_t i = 0; i < n_bits_; ++i) b[i] = s[i];
    return b;
  }
  std::optional<Bits> opt_bits(const char* what) {
    if (!flag(what)) return std::nullopt;
    return bit_list(what);
  }
  template <std::size_t W>
  std::optional<Goal<W>> goal(const char* what) {
    if (!flag(what)) return std::nullopt;
    const std::size_t n = capped(what, row_bytes(), kMaxGoalMasks, sizeof(State<W>));
    if (n == 0) bad(std::string(what) + ": a goal needs at least one mask");
    std::vector<State<W>> masks;
    masks.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      masks.push_back(bits<W>(what));
      if (masks.back().none()) bad(std::string(what) + ": a mask with no bit set");
    }
    return Goal<W>(std::move(masks));
  }
  std::vector<bool> bool_vector(const char* what) {
    const std::size_t n = count(what, 1);
    charge(what, n / 8 + 1, 1);
    std::vector<bool> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = flag(what);
    return v;
  }
  template <class T>
  SavedArray<T> array(const char* what) {
    SavedArray<T> a;
    const std::uint8_t ndim = u8(what);
    if (ndim > 3) bad(std::string(what) + ": an array of " + std::to_string(ndim) + " dimensions (at most 3)");
    std::uint64_t product = 1;
    for (std::uint8_t d = 0; d < ndim; ++d) {
      const std::uint64_t n = u64(what);
      if (n > (std::uint64_t{1} << 40)) bad(std::string(what) + ": an array dimension above 2^40");
      a.shape.push_back(static_cast<std::size_t>(n));
      product = n == 0 ? 0 : (product > (std::uint64_t{1} << 40) / n ? (std::uint64_t{1} << 41) : product * n);
    }
    const std::size_t n = count(what, value_bytes<T>());
    if (n != product) bad(std::string(what) + ": an array's values do not match its shape");
    charge(what, n, sizeof(T));
    a.values.reserve(n);
    for (std::size_t i = 0; i < n; ++i) a.values.push_back(value<T>(what));
    return a;
  }

  void finish() {
    if (remaining() != 0) bad(std::to_string(remaining()) + " unexpected bytes after the last field");
  }

 private:
  template <class T>
  static constexpr std::size_t value_bytes() {
    return std::is_same_v<T, bool> || std::is_same_v<T, std::uint8_t> ? 1 : 8;
  }
  template <class T>
  T value(const char* what) {
    if constexpr (std::is_same_v<T, bool>) return flag(what);
    else if constexpr (std::is_same_v<T, std::uint8_t>) return u8(what);
    else if constexpr (std::is_same_v<T, std::int64_t>) return i64(what);
    else return u64(what);
  }

  becca::detail::ByteReader in_;
  std::size_t n_bits_;
  std::size_t budget_;
  std::size_t initial_budget_ = budget_;
};

AgentConfig read_config(Reader& r) {
  AgentConfig c;
  LearningParams& e = c.engine;
  e.max_length = r.size("engine.max_length");
  e.initial_weight = r.f64("engine.initial_weight");
  e.reinforce_amount = r.f64("engine.reinforce_amount");
  e.weaken_factor = r.f64("engine.weaken_factor");
  e.drop_threshold = r.f64("engine.drop_threshold");
  e.capacity = r.size("engine.capacity");
  RecordingParams& rec = c.recording;
  rec.enabled = r.flag("recording.enabled");
  rec.recurrence_threshold = r.size("recording.recurrence_threshold");
  rec.candidate_capacity = r.size("recording.candidate_capacity");
  rec.forget_after = r.u64("recording.forget_after");
  rec.max_window = r.size("recording.max_window");
  PlannerConfig& p = c.planner;
  p.exploration.start = r.f64("planner.exploration.start");
  p.exploration.end = r.f64("planner.exploration.end");
  p.exploration.half_life = r.f64("planner.exploration.half_life");
  p.discount = r.f64("planner.discount");
  p.failure_weight = r.f64("planner.failure_weight");
  const std::size_t powers = r.capped("planner.discount_power", 8, kMaxSequenceLength + 1, 8);
  if (powers != 0 && powers != kMaxSequenceLength + 1)
    bad("planner.discount_power: expected 0 or " + std::to_string(kMaxSequenceLength + 1) + " entries, got " +
        std::to_string(powers));
  for (std::size_t k = 0; k < powers; ++k) p.discount_power.push_back(r.f64("planner.discount_power"));
  p.min_score = r.f64("planner.min_score");
  p.chains = r.flag("planner.chains");
  p.max_hops = r.size("planner.max_hops");
  p.node_budget = r.size("planner.node_budget");
  p.max_chains = r.size("planner.max_chains");
  p.work_budget = r.size("planner.work_budget");
  p.replan = r.flag("planner.replan");
  p.chain_cache = r.flag("planner.chain_cache");
  p.chain_backoff = r.u64("planner.chain_backoff");
  p.chain_interval = r.u64("planner.chain_interval");
  p.hazard_weight = r.f64("planner.hazard_weight");
  p.hazard_explore_with_goal = r.flag("planner.hazard_explore_with_goal");
  if (r.flag("learned_context")) {
    LearnedContextConfig l;
    l.min_frequency = r.f64("learned_context.min_frequency");
    l.min_recurrence = r.f64("learned_context.min_recurrence");
    l.min_lift = r.f64("learned_context.min_lift");
    l.by_lift = r.flag("learned_context.by_lift");
    l.tails_on_success = r.flag("learned_context.tails_on_success");
    l.erase_loops = r.flag("learned_context.erase_loops");
    l.max_frequency = r.f64("learned_context.max_frequency");
    l.per_goal = r.flag("learned_context.per_goal");
    l.narrow_after = r.i64("learned_context.narrow_after");
    l.narrow_slow = r.flag("learned_context.narrow_slow");
    c.learned_context = l;
  }
  c.learned_within = r.opt_bits("learned_within");
  if (r.flag("coarse_record_view")) {
    CoarseRecordViewConfig v;
    v.min_support = r.i64("coarse_record_view.min_support");
    v.max_frequency = r.f64("coarse_record_view.max_frequency");
    v.first_update = r.i64("coarse_record_view.first_update");
    v.require_cover = r.flag("coarse_record_view.require_cover");
    v.only_if_refined = r.flag("coarse_record_view.only_if_refined");
    c.coarse_record_view = v;
  }
  if (r.flag("goal_replay")) {
    GoalReplayConfig g;
    g.history = r.i64("goal_replay.history");
    g.node_budget = r.i64("goal_replay.node_budget");
    g.set_view = r.flag("goal_replay.set_view");
    g.hold_view = r.flag("goal_replay.hold_view");
    g.scoped = r.flag("goal_replay.scoped");
    c.goal_replay = g;
  }
  c.context_mask = r.opt_bits("context_mask");
  c.record_view = r.opt_bits("record_view");
  c.observation_mask = r.opt_bits("observation_mask");
  const std::size_t rows = r.capped("commands", r.row_bytes(), kMaxCommandRows, sizeof(Bits) + (r.row_bytes() + 7) / 8 * 8);
  for (std::size_t i = 0; i < rows; ++i) c.commands.push_back(r.bit_list("commands"));
  return c;
}

std::optional<Event> read_event(Reader& r) {
  const std::uint8_t v = r.u8("last_event");
  if (v == kNone) return std::nullopt;
  if (v > static_cast<std::uint8_t>(Event::hazard)) bad("last_event: unknown event " + std::to_string(v));
  return static_cast<Event>(v);
}

std::optional<DecisionKind> read_kind(Reader& r, const char* what, bool optional) {
  const std::uint8_t v = r.u8(what);
  if (optional && v == kNone) return std::nullopt;
  if (v >= kDecisionKinds) bad(std::string(what) + ": unknown decision kind " + std::to_string(v));
  return static_cast<DecisionKind>(v);
}

template <std::size_t W>
AgentSaved<W> read_saved(Reader& r) {
  AgentSaved<W> s;
  s.steps = r.u64("steps");
  s.projections_added = r.u64("projections_added");
  s.last_event = read_event(r);
  if (r.flag("decision")) {
    Decision<W> d;
    d.command = r.bits<W>("decision.command");
    d.kind = *read_kind(r, "decision.kind", false);
    d.plan = r.opt_u64("decision.plan");
    if (const auto k = r.opt_u64("decision.steps_to_goal")) {
      if (*k > kMaxSequenceLength) bad("decision.steps_to_goal: above " + std::to_string(kMaxSequenceLength));
      d.steps_to_goal = static_cast<std::size_t>(*k);
    }
    d.subgoal = r.goal<W>("decision.subgoal");
    const std::size_t n = r.capped("decision.chain", 8, kMaxChainIds, 8);
    for (std::size_t i = 0; i < n; ++i) d.chain.push_back(r.u64("decision.chain"));
    d.cancel = r.flag("decision.cancel");
    if (const auto a = r.opt_u64("decision.action_index")) {
      if (*a > (std::uint64_t{1} << 40)) bad("decision.action_index: too large");
      d.action_index = static_cast<std::size_t>(*a);
    }
    s.decision = std::move(d);
  }
  const std::uint64_t state_high = r.u64("rng.state"), state_low = r.u64("rng.state");
  const std::uint64_t inc_high = r.u64("rng.inc"), inc_low = r.u64("rng.inc");
  s.rng.state = make_uint128(state_high, state_low);
  s.rng.inc = make_uint128(inc_high, inc_low);
  s.rng.has_uint32 = r.flag("rng.has_uint32");
  s.rng.uinteger = r.u32("rng.uinteger");
  PlannerState& p = s.planner;
  p.steps = r.u64("planner.steps");
  p.last_decision = read_kind(r, "planner.last_decision", true);
  p.last_plan_id = r.opt_u64("planner.last_plan_id");
  const std::size_t rest = r.capped("planner.chain_rest", 8, kMaxChainIds, 8);
  for (std::size_t i = 0; i < rest; ++i) p.chain_rest.push_back(r.u64("planner.chain_rest"));
  p.chain_final_steps = r.size("planner.chain_final_steps");
  p.chains_started = r.u64("planner.chains_started");
  p.junctions_reached = r.u64("planner.junctions_reached");
  p.follow_steps = r.u64("planner.follow_steps");
  p.replans = r.u64("planner.replans");
  p.empty_searches = r.u64("planner.empty_searches");
  p.skip_searches = r.u64("planner.skip_searches");
  p.next_search = r.u64("planner.next_search");
  s.subgoal = r.goal<W>("planner.subgoal");
  PlannerCaches<W>& c = s.planner_caches;
  c.bound = r.flag("planner_caches.bound");
  c.cache_limit = r.size("planner_caches.cache_limit");
  // At most cache_limit sequences (restore_caches refuses more), at most kMaxSequenceLength states each.
  const std::size_t sequences = r.capped("planner_caches.sequences", 16, c.cache_limit,
                                         sizeof(std::pair<std::uint64_t, std::vector<State<W>>>));
  c.sequences.reserve(sequences);
  for (std::size_t i = 0; i < sequences; ++i) {
    const std::uint64_t id = r.u64("planner_caches.sequences");
    const std::size_t length = r.count("planner_caches.sequences", r.row_bytes());
    if (length > kMaxSequenceLength)
      bad("planner_caches.sequences: a sequence of " + std::to_string(length) + " states (at most " +
          std::to_string(kMaxSequenceLength) + ")");
    r.charge("planner_caches.sequences", length, sizeof(State<W>));
    std::vector<State<W>> sequence;
    for (std::size_t k = 0; k < length; ++k) sequence.push_back(r.bits<W>("planner_caches.sequences"));
    c.sequences.emplace_back(id, std::move(sequence));
  }
  const std::size_t no_chain = r.capped("planner_caches.no_chain", r.row_bytes() + 8, kMaxNoChainEntries,
                                        sizeof(std::pair<State<W>, std::size_t>) + 2 * sizeof(void*));
  c.no_chain.reserve(no_chain);
  for (std::size_t i = 0; i < no_chain; ++i) {
    State<W> state = r.bits<W>("planner_caches.no_chain");
    c.no_chain.emplace_back(state, r.size("planner_caches.no_chain"));
  }
  if (r.flag("bit_statistics")) {
    BitStatisticsState b;
    b.n_bits = r.i64("bit_statistics.n_bits");
    b.states = r.i64("bit_statistics.states");
    b.goal_states = r.i64("bit_statistics.goal_states");
    b.counts = r.array<std::int64_t>("bit_statistics.counts");
    b.goal_counts = r.array<std::int64_t>("bit_statistics.goal_counts");
    if (r.flag("bit_statistics.intervals")) {
      b.intervals = r.i64("bit_statistics.intervals");
      b.interval_counts = r.array<std::int64_t>("bit_statistics.interval_counts");
      b.throughout_counts = r.array<std::int64_t>("bit_statistics.throughout_counts");
      b.interval_states = r.i64("bit_statistics.interval_states");
      b.interval_any = r.bool_vector("bit_statistics.interval_any");
      b.interval_all = r.bool_vector("bit_statistics.interval_all");
    }
    s.bit_statistics = std::move(b);
  }
  if (r.flag("learned_projection")) {
    LearnedProjectionState l;
    const std::size_t goals =
        r.capped("learned_projection.goals", 3 * 9, kMaxLearnedGoals, sizeof(LearnedProjectionState::Goal));
    for (std::size_t i = 0; i < goals; ++i) {
      LearnedProjectionState::Goal g;
      g.masks = r.array<std::uint8_t>("learned_projection.goals.masks");
      g.goal_states = r.i64("learned_projection.goals.goal_states");
      g.goal_counts = r.array<std::uint64_t>("learned_projection.goals.goal_counts");
      l.goals.push_back(std::move(g));
    }
    if (r.flag("learned_projection.narrowing")) {
      LearnedProjectionState::Narrowing n;
      n.plans = r.array<std::int64_t>("learned_projection.narrowing.plans");
      n.successes = r.array<std::int64_t>("learned_projection.narrowing.successes");
      n.starts = r.array<std::uint8_t>("learned_projection.narrowing.starts");
      if (r.flag("learned_projection.narrowing.followed")) {
        LearnedProjectionState::Followed f;
        f.plan = r.i64("learned_projection.narrowing.followed.plan");
        f.weight = r.f64("learned_projection.narrowing.followed.weight");
        f.state = r.array<std::uint8_t>("learned_projection.narrowing.followed.state");
        n.followed = std::move(f);
      }
      n.narrowed = r.i64("learned_projection.narrowing.narrowed");
      l.narrowing = std::move(n);
    }
    s.learned_projection = std::move(l);
  }
  if (r.flag("co_activation")) {
    CoActivationState a;
    a.n_bits = r.i64("co_activation.n_bits");
    a.states = r.i64("co_activation.states");
    a.pairs = r.array<std::int64_t>("co_activation.pairs");
    s.co_activation = std::move(a);
  }
  if (r.flag("goal_replay")) {
    GoalReplayState g;
    g.seen = r.i64("goal_replay.seen");
    g.states = r.array<std::uint8_t>("goal_replay.states");
    g.starts = r.array<bool>("goal_replay.starts");
    g.next_starts = r.flag("goal_replay.next_starts");
    if (r.flag("goal_replay.view")) g.view = r.bool_vector("goal_replay.view");
    g.coarse_held = r.flag("goal_replay.coarse_held");
    const std::size_t reached = r.count("goal_replay.reached", 9);
    r.charge("goal_replay.reached", reached, sizeof(SavedArray<bool>));
    for (std::size_t i = 0; i < reached; ++i) g.reached.push_back(r.array<bool>("goal_replay.reached"));
    const std::uint8_t goal_reached = r.u8("goal_replay.goal_reached");
    if (goal_reached != kNone) {
      if (goal_reached > 1) bad("goal_replay.goal_reached: must be 0, 1 or 255 (unknown)");
      g.goal_reached = goal_reached == 1;
    }
    s.goal_replay = std::move(g);
  }
  s.coarse_held = r.flag("coarse_held");
  const std::size_t engine = r.count("engine", 1);
  r.charge("engine", engine, 1);
  s.engine.resize(engine);
  r.raw(s.engine.data(), engine, "engine");
  return s;
}

void write_extras(Writer& w, const AgentFileExtras& extras) {
  w.count(extras.size());
  for (const auto& [key, value] : extras) {
    w.count(key.size());
    w.raw(reinterpret_cast<const std::uint8_t*>(key.data()), key.size());
    w.count(value.size());
    w.raw(value.data(), value.size());
  }
}

AgentFileExtras read_extras(Reader& r) {
  AgentFileExtras extras;
  const std::size_t n = r.count("extras", 17);
  if (n > kMaxExtras) bad("extras: " + std::to_string(n) + " entries (at most " + std::to_string(kMaxExtras) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t key_length = r.count("extras key", 1);
    if (key_length < 1 || key_length > kMaxExtraKey)
      bad("extras: a key of " + std::to_string(key_length) + " bytes (1 to " + std::to_string(kMaxExtraKey) + ")");
    std::string key(key_length, '\0');
    r.raw(reinterpret_cast<std::uint8_t*>(key.data()), key_length, "extras key");
    if (!valid_utf8(key)) bad("extras: a key that is not valid UTF-8");
    const std::size_t value_length = r.count("extras value", 1);
    r.charge("extras value", value_length, 1);
    std::vector<std::uint8_t> value(value_length);
    r.raw(value.data(), value_length, "extras value");
    if (!extras.emplace(std::move(key), std::move(value)).second) bad("extras: a key appears twice");
  }
  return extras;
}

void check_extras(const AgentFileExtras& extras) {
  if (extras.size() > kMaxExtras)
    throw std::invalid_argument("extras: at most " + std::to_string(kMaxExtras) + " entries, got " +
                                std::to_string(extras.size()));
  for (const auto& [key, value] : extras) {
    if (key.empty() || key.size() > kMaxExtraKey)
      throw std::invalid_argument("extras: a key must have 1 to " + std::to_string(kMaxExtraKey) + " bytes, got " +
                                  std::to_string(key.size()));
    if (!valid_utf8(key)) throw std::invalid_argument("extras: a key must be valid UTF-8");
  }
}

std::uint32_t read_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
std::uint64_t read_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

template <std::size_t W>
std::unique_ptr<Agent<W>> parse(const std::uint8_t* body, std::size_t size, std::size_t n_bits,
                                AgentFileExtras& extras) {
  const std::size_t budget = size > (std::numeric_limits<std::size_t>::max() - kBudgetBase) / kBudgetFactor
                                 ? std::numeric_limits<std::size_t>::max()
                                 : kBudgetFactor * size + kBudgetBase;
  Reader r(body, size, n_bits, budget);
  try {
    const State<W> command_mask = r.bits<W>("command_mask");
    std::optional<std::uint64_t> seed = r.opt_u64("seed");
    std::optional<Goal<W>> goal = r.goal<W>("goal");
    std::optional<Goal<W>> hazard = r.goal<W>("hazard");
    AgentConfig config = read_config(r);
    AgentSaved<W> saved = read_saved<W>(r);
    extras = read_extras(r);
    r.finish();
    auto agent = std::make_unique<Agent<W>>(n_bits, command_mask, std::move(goal), std::move(hazard), seed,
                                            std::move(config));
    agent->restore(saved);
    return agent;
  } catch (const AgentFileError&) {
    throw;
  } catch (const FormatError& e) {
    bad(e.what());
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  } catch (const std::out_of_range& e) {
    bad(e.what());
  } catch (const std::logic_error& e) {
    bad(e.what());
  } catch (const std::bad_alloc&) {
    bad("out of memory while loading");
  } catch (const std::system_error& e) {
    bad(std::string("while making the agent: ") + e.what());
  } catch (const std::runtime_error& e) {
    bad(e.what());
  }
}

}  // namespace

template <std::size_t W>
std::vector<std::uint8_t> to_bytes(const Agent<W>& agent, const AgentFileExtras& extras) {
  check_extras(extras);
  const AgentSaved<W> saved = agent.saved();
  Writer w(agent.n_bits());
  w.bits<W>(agent.command_mask());
  w.opt_u64(agent.seed());
  w.goal<W>(saved.goal);  // (taken with the rest under the agent's lock: one snapshot)
  w.goal<W>(saved.hazard);
  write_config(w, agent.config());
  write_saved<W>(w, saved);
  write_extras(w, extras);
  std::vector<std::uint8_t> body = w.finish_body();
  body.resize(body.size() - 4);  // (ByteWriter::finish appends a CRC; the file's covers the header too)
  becca::detail::ByteWriter out;
  out.raw(kAgentFileMagic, 8);
  out.u32(kAgentFileVersion);
  out.u32(static_cast<std::uint32_t>(W));
  out.u32(static_cast<std::uint32_t>(agent.n_bits()));
  out.u64(body.size());
  out.raw(reinterpret_cast<const char*>(body.data()), body.size());
  return out.finish();
}

template <std::size_t W>
void save(const Agent<W>& agent, const std::string& path, const AgentFileExtras& extras) {
  becca::detail::check_path(path);
  becca::detail::write_atomically(path, to_bytes<W>(agent, extras));
}

AgentFileHeader check_agent_file_header(const std::uint8_t* data, std::size_t available, std::size_t size) {
  if (available < 12 || size < 12)
    bad("truncated: " + std::to_string(size) + " bytes, the header alone needs " +
        std::to_string(kAgentFileHeaderSize));
  if (std::memcmp(data, kAgentFileMagic, 8) != 0) {
    if (std::memcmp(data, kEngineMagic, 8) == 0) bad("this is an engine file, not an agent file (becca::load_engine)");
    if (std::memcmp(data, kLibraryMagic, 8) == 0)
      bad("this is a sequence library file, not an agent file (becca::load_library)");
    bad("not a becca agent file (bad magic bytes)");
  }
  AgentFileHeader h;
  h.version = read_u32(data + 8);
  if (h.version == 1)
    bad("version 1 (the JSON agent file of becca_cpp's Python Agent before format version 2) is not read by C++; "
        "load it in Python with a becca_cpp release that reads version 1 (bc.Agent.load) and save it again to "
        "convert it to version 2");
  if (h.version > kAgentFileVersion)
    bad("version " + std::to_string(h.version) + " is newer than this build reads (version " +
        std::to_string(kAgentFileVersion) + "); use a newer becca");
  if (h.version != kAgentFileVersion) bad("unknown version " + std::to_string(h.version));
  if (available < kAgentFileHeaderSize || size < kAgentFileHeaderSize)
    bad("truncated: " + std::to_string(size) + " bytes, the header alone needs " +
        std::to_string(kAgentFileHeaderSize));
  h.width = read_u32(data + 12);
  h.n_bits = read_u32(data + 16);
  h.body_length = read_u64(data + 20);
  if (h.width != 64 && h.width != 256 && h.width != 1024)
    bad("width " + std::to_string(h.width) + " (expected 64, 256 or 1024)");
  if (h.n_bits < 1 || h.n_bits > h.width)
    bad("n_bits " + std::to_string(h.n_bits) + " (expected 1.." + std::to_string(h.width) + ")");
  const std::uint64_t expected = kAgentFileHeaderSize + 4 + h.body_length;
  if (h.body_length > size || expected != size)
    bad("the file has " + std::to_string(size) + " bytes, its header says " +
        (h.body_length > size ? std::string("more") : std::to_string(expected)) + ": truncated or damaged");
  return h;
}

LoadedAgent from_bytes(const std::uint8_t* data, std::size_t size) {
  const AgentFileHeader h = check_agent_file_header(data, size, size);
  if (read_u32(data + size - 4) != crc32(data, size - 4)) bad("checksum mismatch: the file is corrupted or truncated");
  const std::uint8_t* body = data + kAgentFileHeaderSize;
  const std::size_t body_size = static_cast<std::size_t>(h.body_length);
  LoadedAgent loaded;
  switch (h.width) {
    case 64: loaded.agent = parse<64>(body, body_size, h.n_bits, loaded.extras); break;
    case 256: loaded.agent = parse<256>(body, body_size, h.n_bits, loaded.extras); break;
    default: loaded.agent = parse<1024>(body, body_size, h.n_bits, loaded.extras); break;
  }
  return loaded;
}

LoadedAgent load(const std::string& path) {
  becca::detail::InputFile file;
  becca::detail::open_input(path, file);
  std::uint8_t head[kAgentFileHeaderSize] = {};
  file.stream.read(reinterpret_cast<char*>(head), kAgentFileHeaderSize);
  const auto got = static_cast<std::size_t>(file.stream.gcount());
  check_agent_file_header(head, got, file.size);  // before reading the rest: the size is the header's
  std::vector<std::uint8_t> data(file.size);
  file.stream.seekg(0);
  file.stream.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (static_cast<std::size_t>(file.stream.gcount()) != data.size())
    throw IoError("error while reading '" + path + "' (it changed or shrank while being read)");
  return from_bytes(data);
}

template <std::size_t W>
std::unique_ptr<Agent<W>> load_as(const std::string& path, AgentFileExtras* extras) {
  LoadedAgent loaded = load(path);
  auto* agent = std::get_if<std::unique_ptr<Agent<W>>>(&loaded.agent);
  if (agent == nullptr)
    bad("'" + path + "' holds an agent of another width than " + std::to_string(W));
  if (extras != nullptr) *extras = std::move(loaded.extras);
  return std::move(*agent);
}

template std::vector<std::uint8_t> to_bytes<64>(const Agent<64>&, const AgentFileExtras&);
template std::vector<std::uint8_t> to_bytes<256>(const Agent<256>&, const AgentFileExtras&);
template std::vector<std::uint8_t> to_bytes<1024>(const Agent<1024>&, const AgentFileExtras&);
template void save<64>(const Agent<64>&, const std::string&, const AgentFileExtras&);
template void save<256>(const Agent<256>&, const std::string&, const AgentFileExtras&);
template void save<1024>(const Agent<1024>&, const std::string&, const AgentFileExtras&);
template std::unique_ptr<Agent<64>> load_as<64>(const std::string&, AgentFileExtras*);
template std::unique_ptr<Agent<256>> load_as<256>(const std::string&, AgentFileExtras*);
template std::unique_ptr<Agent<1024>> load_as<1024>(const std::string&, AgentFileExtras*);

}  // namespace becca::agent
