// The Planner's rule (see planner.hpp; python/becca_cpp/planner.py is the reference it
// reproduces, statement for statement where the order matters for the random stream or the
// caches).
#include "becca/agent/planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>

namespace becca::agent {

namespace {

std::string number(double value) {
  std::string text = std::to_string(value);
  return text;
}

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

}  // namespace

void PlannerConfig::validate() const {
  exploration.validate();
  if (!(discount > 0.0 && discount <= 1.0))
    fail("Planner.discount: expected a number in (0, 1], got " + number(discount));
  if (!(failure_weight >= 0.0) || std::isinf(failure_weight))
    fail("Planner.failure_weight: expected a finite number >= 0, got " + number(failure_weight));
  if (std::isnan(min_score)) fail("Planner.min_score: expected a number, got nan");
  if (!(hazard_weight >= 0.0) || std::isinf(hazard_weight))
    fail("Planner.hazard_weight: expected a finite number >= 0, got " + number(hazard_weight));
  if (hazard_goal_explore_horizon > kMaxSequenceLength)
    fail("Planner.hazard_goal_explore_horizon: expected an int in [0, " + std::to_string(kMaxSequenceLength) +
         "], got " + std::to_string(hazard_goal_explore_horizon));
  if (!discount_power.empty()) {
    if (discount_power.size() != kMaxSequenceLength + 1)
      fail("Planner.discount_power: expected " + std::to_string(kMaxSequenceLength + 1) + " entries (or none), got " +
           std::to_string(discount_power.size()));
    for (const double power : discount_power)
      if (!std::isfinite(power)) fail("Planner.discount_power: expected finite values, got " + number(power));
  }
  // Bounded so step + chain_interval (steps <= 2^62) cannot overflow, and a saved state stays loadable.
  if (chain_interval > kMaxPlannerCounter)
    fail("Planner.chain_interval: expected at most 2^62, got " + std::to_string(chain_interval));
  if (chain_backoff > kMaxPlannerCounter)
    fail("Planner.chain_backoff: expected at most 2^62, got " + std::to_string(chain_backoff));
  try {
    limits().validate();
  } catch (const std::invalid_argument& error) {
    fail(std::string("Planner.") + error.what());
  }
}

template <std::size_t W>
Planner<W>::Planner(PlannerConfig config) : config_(std::move(config)) {
  config_.validate();
  weighing_.failure_weight = config_.failure_weight;
  // discount ** (k - 1) for k = 0..16, as Python's float ** (the C library's pow).
  weighing_.discount_power = config_.discount_power;
  if (weighing_.discount_power.empty()) {
    weighing_.discount_power.resize(kMaxSequenceLength + 1);
    for (std::size_t k = 0; k <= kMaxSequenceLength; ++k)
      weighing_.discount_power[k] = std::pow(config_.discount, static_cast<double>(k) - 1.0);
  }
  if (config_.hazard_goal_explore_horizon > 0) {
    horizon_power_ = weighing_.discount_power;
    for (std::size_t k = config_.hazard_goal_explore_horizon + 1; k < horizon_power_.size(); ++k)
      horizon_power_[k] = 0.0;
  }
}

template <std::size_t W>
void Planner<W>::set_exploration(const ExplorationSchedule& schedule) {
  schedule.validate();
  config_.exploration = schedule;
}

template <std::size_t W>
void Planner<W>::bind(const Engine<W>& engine, const std::vector<State<W>>& commands) {
  if (commands.empty()) fail("commands: expected at least one command (a 2-D (n_commands >= 1, n_bits) array)");
  engine_ = &engine;
  library_ = &engine.library();
  commands_ = commands;
  command_mask_.reset();
  for (const State<W>& row : commands_) command_mask_ |= row;
  cache_.clear();
  cache_limit_ = kMinCacheLimit;
}

template <std::size_t W>
const typename Planner<W>::Sequence* Planner<W>::cached(std::uint64_t id) const {
  const auto it = cache_.find(id);
  return it == cache_.end() ? nullptr : &it->second;
}

// Python's _load_plan: a copy of a stored sequence (none if the library no longer holds it);
// a full cache is first swept of the sequences the library has dropped.
template <std::size_t W>
const typename Planner<W>::Sequence* Planner<W>::load_plan(std::uint64_t id) {
  if (!library_->contains(id)) return nullptr;
  Sequence elements = library_->sequence(id);
  if (cache_.size() >= cache_limit_) prune_cache();
  Sequence& slot = cache_[id];
  slot = std::move(elements);
  return &slot;
}

template <std::size_t W>
void Planner<W>::prune_cache() {
  const std::vector<std::uint64_t> ids = library_->ids();
  const std::unordered_set<std::uint64_t> stored(ids.begin(), ids.end());
  for (auto it = cache_.begin(); it != cache_.end();) {
    if (stored.count(it->first) == 0)
      it = cache_.erase(it);
    else
      ++it;
  }
  cache_limit_ = std::max(kMinCacheLimit, 2 * cache_.size());
}

template <std::size_t W>
const State<W>& Planner<W>::first_of(std::uint64_t id) {
  const Sequence* sequence = cached(id);
  if (sequence == nullptr) sequence = load_plan(id);
  if (sequence == nullptr) throw std::out_of_range("sequence " + std::to_string(id) + " is not stored");
  return sequence->front();
}

template <std::size_t W>
bool Planner<W>::starts_in(std::uint64_t id, const State<W>& state) {
  if (!library_->contains(id)) return false;
  return is_subset<W>(first_of(id), state);
}

template <std::size_t W>
Decision<W> Planner<W>::decided(Decision<W> decision) {
  state_.last_decision = decision.kind;
  state_.last_plan_id = decision.plan;
  return decision;
}

template <std::size_t W>
Decision<W> Planner<W>::explore(DecisionKind kind, RandomSource& rng, bool cancel) {
  Decision<W> d;
  if (commands_.empty()) throw std::logic_error("Planner: no commands to explore with");
  // A random source other than PCG64 (a Python object's random()) may give anything: a value
  // outside [0, 1) (NaN included) would index outside the commands.
  const double draw = rng.random();
  if (!(draw >= 0.0 && draw < 1.0)) {
    throw std::invalid_argument("Planner: the random source's random() gave " + std::to_string(draw) +
                                ", outside [0, 1)");
  }
  std::size_t index;
  const HazardDanger<W>* known = has_goal_ && !config_.hazard_explore_with_goal ? nullptr
                                 : has_goal_ && config_.hazard_goal_explore_horizon > 0 ? explore_danger()
                                                                                        : danger();
  if (known == nullptr || known->empty()) {
    index = static_cast<std::size_t>(draw * static_cast<double>(commands_.size()));
  } else {
    // Hazards: uniformly among the rows of least known danger.
    std::vector<std::size_t> safest;
    double least = 0.0;
    for (std::size_t i = 0; i < commands_.size(); ++i) {
      const double d = known->of(commands_[i] & command_mask_);
      if (safest.empty() || d < least) {
        safest.assign(1, i);
        least = d;
      } else if (d == least) {
        safest.push_back(i);
      }
    }
    const auto pick = static_cast<std::size_t>(draw * static_cast<double>(safest.size()));
    index = pick < safest.size() ? safest[pick] : commands_.size();
  }
  if (index >= commands_.size()) throw std::invalid_argument("Planner: a random draw indexed past the commands");
  d.command = commands_[index] & command_mask_;
  d.action_index = index;
  d.kind = kind;
  d.cancel = cancel;
  return decided(std::move(d));
}

template <std::size_t W>
const HazardDanger<W>* Planner<W>::danger() {
  if (hazard_ == nullptr) return nullptr;
  if (!danger_) danger_ = engine_->hazard_danger(*hazard_, command_mask_, weighing_.discount_power);
  return &*danger_;
}

template <std::size_t W>
const HazardDanger<W>* Planner<W>::explore_danger() {
  if (hazard_ == nullptr) return nullptr;
  if (!near_danger_) near_danger_ = engine_->hazard_danger(*hazard_, command_mask_, horizon_power_);
  return &*near_danger_;
}

template <std::size_t W>
Decision<W> Planner<W>::choose(const Engine<W>& engine, const State<W>& state, const Goal<W>& goal,
                               const std::vector<State<W>>& commands, RandomSource rng) {
  return choose(engine, state, &goal, nullptr, commands, rng);
}

template <std::size_t W>
Decision<W> Planner<W>::choose(const Engine<W>& engine, const State<W>& state, const Goal<W>* goal_ptr,
                               const Goal<W>* hazard, const std::vector<State<W>>& commands, RandomSource rng) {
  if (goal_ptr == nullptr && hazard == nullptr) fail("Planner.choose: needs a goal, a hazard or both");
  if (&engine != engine_ || commands != commands_) bind(engine, commands);
  hazard_ = hazard;
  has_goal_ = goal_ptr != nullptr;
  danger_.reset();
  near_danger_.reset();
  struct Clear {  // the hazard is this call's only
    Planner* self;
    ~Clear() {
      self->hazard_ = nullptr;
      self->danger_.reset();
      self->near_danger_.reset();
    }
  } clear{this};
  const std::uint64_t step = state_.steps;
  state_.steps = step + 1;

  // 1. Keep following the plan the Engine holds an expectation for.
  bool cancel = false;
  if (const auto following = engine.following()) {
    const Sequence* plan = cached(*following);
    if (plan == nullptr) plan = load_plan(*following);
    if (plan != nullptr) {
      if (config_.replan && !subgoal_ && goal_ptr != nullptr) {
        if (auto decision = replan(engine, *goal_ptr)) return std::move(*decision);
      }
      const std::size_t next = engine.steps_followed() + 1;
      if (next >= plan->size()) throw std::logic_error("Planner: the followed plan has no element " + std::to_string(next));
      Decision<W> d;
      d.command = (*plan)[next] & command_mask_;
      d.kind = DecisionKind::continue_plan;
      d.plan = *following;
      d.subgoal = subgoal_;
      d.chain = state_.chain_rest;
      return decided(std::move(d));
    }
    cancel = true;  // its sequence is gone (evicted): nothing left to follow
  }

  // 2. A chain segment has ended: the rest of the chain stays at its junction only.
  if (subgoal_) {
    if (subgoal_->satisfied(state))
      ++state_.junctions_reached;
    else
      state_.chain_rest.clear();
    subgoal_.reset();
  }

  // 3. Weigh the plans from here (one Engine query).
  if (goal_ptr == nullptr) {  // hazards alone: nothing to weigh, explore away from them
    state_.last_plan_id.reset();
    state_.chain_rest.clear();
    const bool unfamiliar = engine.library().count_matching(state) == 0;
    return explore(unfamiliar ? DecisionKind::explore_unfamiliar : DecisionKind::explore_no_plan, rng, cancel);
  }
  const Goal<W>& goal = *goal_ptr;
  const PlanChoice<W> choice = hazard == nullptr ? engine.plan_choice(goal, command_mask_, weighing_)
                                                 : engine.plan_choice(goal, command_mask_, weighing_, *danger(),
                                                                      config_.hazard_weight);
  state_.last_plan_id.reset();
  if (choice.matches == 0) {
    state_.chain_rest.clear();
    return explore(DecisionKind::explore_unfamiliar, rng, cancel);
  }
  if (!choice.chosen || !(choice.score > config_.min_score))
    return chain_or_explore(engine, state, goal, rng, step, cancel);
  state_.chain_rest.clear();  // a direct plan to the real goal beats the rest of a chain
  const double epsilon = config_.exploration(step);
  if (epsilon > 0.0 && rng.random() < epsilon) return explore(DecisionKind::explore_epsilon, rng, cancel);
  return follow(choice, cancel);
}

// Starts following the direct plan `choice` chose (the first choice of a step, or a replan).
template <std::size_t W>
Decision<W> Planner<W>::follow(const PlanChoice<W>& choice, bool cancel) {
  state_.follow_steps = choice.steps_to_goal;
  Decision<W> d;
  d.command = choice.command;
  d.kind = DecisionKind::follow;
  d.plan = choice.id;
  d.steps_to_goal = choice.steps_to_goal;
  d.cancel = cancel;
  return decided(std::move(d));
}

template <std::size_t W>
std::optional<Decision<W>> Planner<W>::replan(const Engine<W>& engine, const Goal<W>& goal) {
  const auto remaining = static_cast<std::int64_t>(state_.follow_steps) - static_cast<std::int64_t>(engine.steps_followed());
  if (remaining <= 1) return std::nullopt;
  // The weighing with this query's bound, set on the member for the query and put back after it
  // (a copy would allocate its discount table at every followed step).
  struct Bound {
    PlanWeighing& weighing;
    std::size_t max_steps;
    bool counts;
    ~Bound() {
      weighing.max_steps = max_steps;
      weighing.counts = counts;
    }
  } bound{weighing_, weighing_.max_steps, weighing_.counts};
  weighing_.max_steps = static_cast<std::size_t>(remaining);
  weighing_.counts = false;  // only the choice is used
  const PlanChoice<W> choice = hazard_ == nullptr ? engine.plan_choice(goal, command_mask_, weighing_)
                                                  : engine.plan_choice(goal, command_mask_, weighing_, *danger(),
                                                                       config_.hazard_weight);
  if (!choice.chosen || !(choice.score > config_.min_score)) return std::nullopt;
  ++state_.replans;
  return follow(choice, true);  // the plan followed until now is dropped
}

template <std::size_t W>
Decision<W> Planner<W>::chain_or_explore(const Engine<W>& engine, const State<W>& state, const Goal<W>& goal,
                                         RandomSource& rng, std::uint64_t step, bool cancel) {
  if (!config_.chains) return explore(DecisionKind::explore_no_plan, rng, cancel);
  std::vector<std::uint64_t> rest = std::move(state_.chain_rest);
  std::size_t final_steps = state_.chain_final_steps;
  state_.chain_rest.clear();
  bool new_chain = false;
  bool applies = !rest.empty() && starts_in(rest[0], state);
  for (std::size_t i = 1; applies && i < rest.size(); ++i) applies = library_->contains(rest[i]);
  if (!applies) {
    rest.clear();  // none, or it no longer applies here, or a later sequence was evicted
    if (config_.chain_cache) {
      const auto it = no_chain_.find(state);
      if (it != no_chain_.end() && it->second == library_->size())
        return explore(DecisionKind::explore_no_plan, rng, cancel);
    }
    if (state_.skip_searches > 0) {
      --state_.skip_searches;
      return explore(DecisionKind::explore_no_plan, rng, cancel);
    }
    if (step < state_.next_search) return explore(DecisionKind::explore_no_plan, rng, cancel);
    const std::vector<Chain<W>> found = engine.chains(goal, config_.limits());
    if (config_.chain_interval) state_.next_search = step + config_.chain_interval;
    // A 1-hop chain is a direct plan, already weighed (and found not good enough) above.
    const Chain<W>* chain = nullptr;
    for (const Chain<W>& c : found)
      if (c.hops() >= 2) {
        chain = &c;
        break;
      }
    if (config_.chain_backoff) {
      if (chain != nullptr) {
        state_.empty_searches = 0;
      } else {
        ++state_.empty_searches;
        const std::uint64_t exponent = std::min<std::uint64_t>(state_.empty_searches - 1, 30);
        state_.skip_searches = std::min<std::uint64_t>(std::uint64_t{1} << exponent, config_.chain_backoff);
      }
    }
    if (config_.chain_cache && chain == nullptr) {
      if (no_chain_.size() >= kMaxNoChain) no_chain_.clear();
      no_chain_[state] = library_->size();
    }
    if (chain != nullptr) {
      std::size_t covered = 0;
      bool all_stored = true;
      for (std::size_t i = 0; i + 1 < chain->ids.size(); ++i) {
        const Sequence* sequence = load_plan(chain->ids[i]);
        if (sequence == nullptr)
          all_stored = false;
        else
          covered += sequence->size() - 1;
      }
      if (all_stored) {
        rest = chain->ids;
        new_chain = true;
        final_steps = chain->steps_to_goal - covered;
      }
    }
  }
  if (rest.empty()) return explore(DecisionKind::explore_no_plan, rng, cancel);
  const double epsilon = config_.exploration(step);
  if (epsilon > 0.0 && rng.random() < epsilon) return explore(DecisionKind::explore_epsilon, rng, cancel);
  if (new_chain) ++state_.chains_started;
  return follow_segment(std::move(rest), final_steps, cancel);
}

template <std::size_t W>
Decision<W> Planner<W>::follow_segment(std::vector<std::uint64_t> rest, std::size_t final_steps, bool cancel) {
  const std::uint64_t id = rest[0];
  const Sequence* plan = cached(id);
  if (plan == nullptr) plan = load_plan(id);
  if (plan == nullptr) throw std::out_of_range("sequence " + std::to_string(id) + " is not stored");
  const State<W> first_command = (*plan)[1] & command_mask_;
  const State<W> last = plan->back();
  const std::size_t length = plan->size();
  std::size_t steps;
  if (rest.size() == 1) {  // the last sequence: judged against the real goal
    steps = final_steps;
  } else {
    // Sub-goal: the next sequence's first element (what must hold for it to match; it is
    // contained in the junction, this sequence's last element).
    State<W> mask = first_of(rest[1]);
    if (mask.none()) mask = last;
    subgoal_.emplace(mask);
    steps = length - 1;
  }
  state_.chain_rest.assign(rest.begin() + 1, rest.end());
  state_.chain_final_steps = final_steps;
  Decision<W> d;
  d.command = first_command;
  d.kind = DecisionKind::follow_chain;
  d.plan = id;
  d.steps_to_goal = steps;
  d.subgoal = subgoal_;
  d.chain = state_.chain_rest;
  d.cancel = cancel;
  return decided(std::move(d));
}

template <std::size_t W>
void Planner<W>::reset() {
  state_.last_decision.reset();
  state_.last_plan_id.reset();
  drop_chain();
}

template <std::size_t W>
void Planner<W>::drop_chain() {
  subgoal_.reset();
  state_.chain_rest.clear();
  no_chain_.clear();  // the goal may have changed: cached empty searches were for the old one
  state_.empty_searches = 0;
  state_.skip_searches = 0;
  state_.next_search = 0;
}

template <std::size_t W>
void Planner<W>::set_state(const PlannerState& s, std::optional<Goal<W>> subgoal) {
  auto counter = [](const char* name, std::uint64_t value, std::uint64_t high) {
    if (value > high)
      fail(std::string("planner state: '") + name + "' must be an int from 0 to " + std::to_string(high) + ", got " +
           std::to_string(value));
  };
  counter("steps", s.steps, kMaxPlannerCounter);
  counter("chains_started", s.chains_started, kMaxPlannerCounter);
  counter("junctions_reached", s.junctions_reached, kMaxPlannerCounter);
  counter("replans", s.replans, kMaxPlannerCounter);
  counter("empty_searches", s.empty_searches, kMaxPlannerCounter);
  counter("chain_final_steps", s.chain_final_steps, kMaxSequenceLength);
  counter("follow_steps", s.follow_steps, kMaxSequenceLength);
  if (s.skip_searches > config_.chain_backoff)
    fail("planner state: 'skip_searches' must be at most chain_backoff = " + std::to_string(config_.chain_backoff) +
         ", got " + std::to_string(s.skip_searches));
  // steps <= 2^62 and chain_interval <= 2^62 (validate): the sum does not overflow. (choose sets
  // next_search to a step + chain_interval, which may pass 2^62: no bound of its own.)
  if (s.next_search > s.steps + config_.chain_interval)
    fail("planner state: 'next_search' must be at most steps + chain_interval = " +
         std::to_string(s.steps + config_.chain_interval) + ", got " + std::to_string(s.next_search));
  if (s.last_plan_id && *s.last_plan_id > kMaxPlannerId) counter("last_plan_id", *s.last_plan_id, kMaxPlannerId);
  const std::size_t max_rest = config_.max_hops > 0 ? config_.max_hops - 1 : 0;
  if (s.chain_rest.size() > max_rest)
    fail("planner state: 'chain_rest' must be a list of at most max_hops - 1 = " + std::to_string(max_rest) +
         " sequence ids");
  for (const std::uint64_t id : s.chain_rest) counter("chain_rest", id, kMaxPlannerId);
  state_ = s;
  subgoal_ = std::move(subgoal);
}

template <std::size_t W>
PlannerCaches<W> Planner<W>::caches() const {
  PlannerCaches<W> c;
  c.bound = engine_ != nullptr;
  c.cache_limit = cache_limit_;
  for (const auto& [id, sequence] : cache_) c.sequences.emplace_back(id, sequence);
  std::sort(c.sequences.begin(), c.sequences.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [state, size] : no_chain_) c.no_chain.emplace_back(state, size);
  std::sort(c.no_chain.begin(), c.no_chain.end(),
            [](const auto& a, const auto& b) { return to_words<W>(a.first) < to_words<W>(b.first); });
  return c;
}

template <std::size_t W>
void Planner<W>::check_caches(const Engine<W>& engine, const PlannerCaches<W>& c) const {
  const std::string where = "planner caches: ";
  if (!c.bound) {
    if (!c.sequences.empty() || !c.no_chain.empty())
      fail(where + "caches of a Planner that has not chosen yet must be empty");
    return;
  }
  constexpr std::size_t kMaxCacheLimit = std::size_t{1} << 40;
  if (c.cache_limit < kMinCacheLimit || c.cache_limit > kMaxCacheLimit)
    fail(where + "'cache_limit' must be from " + std::to_string(kMinCacheLimit) + " to 2^40, got " +
         std::to_string(c.cache_limit));
  // The cache grows to twice what it holds of the library (prune_cache), so with a capacity
  // its limit is at most max(256, 2 x capacity).
  const std::size_t capacity = engine.params().capacity;
  if (capacity > 0 && capacity < kMaxCacheLimit / 2 && c.cache_limit > std::max(kMinCacheLimit, 2 * capacity))
    fail(where + "'cache_limit' = " + std::to_string(c.cache_limit) + " exceeds max(256, 2 x capacity) = " +
         std::to_string(std::max(kMinCacheLimit, 2 * capacity)));
  if (c.sequences.size() > c.cache_limit)
    fail(where + std::to_string(c.sequences.size()) + " cached sequences exceed 'cache_limit' = " +
         std::to_string(c.cache_limit));
  const auto following = engine.following();
  std::unordered_set<std::uint64_t> seen;
  for (const auto& [id, sequence] : c.sequences) {
    const std::string what = where + "sequence " + std::to_string(id) + ": ";
    if (id > kMaxPlannerId) fail(where + "a sequence id above 2^63 - 1");
    if (!seen.insert(id).second) fail(what + "cached twice");
    if (sequence.size() < 2 || sequence.size() > kMaxSequenceLength)
      fail(what + "expected 2.." + std::to_string(kMaxSequenceLength) + " states, got " +
           std::to_string(sequence.size()));
    for (const State<W>& s : sequence)
      if (!fits_in<W>(s, engine.n_bits()))
        fail(what + "a state has a bit set at or above n_bits = " + std::to_string(engine.n_bits()));
    if (engine.library().contains(id) && engine.library().sequence(id) != sequence)
      fail(what + "the copy differs from the library's sequence of that id");
    if (following && *following == id && engine.expectation()->plan != sequence)
      fail(what + "the copy differs from the plan the engine follows");
  }
  if (c.no_chain.size() > kMaxNoChain)
    fail(where + "at most " + std::to_string(kMaxNoChain) + " cached empty searches, got " +
         std::to_string(c.no_chain.size()));
  std::unordered_set<State<W>> states;
  for (const auto& [state, size] : c.no_chain) {
    if (!fits_in<W>(state, engine.n_bits()))
      fail(where + "a cached empty search's state has a bit set at or above n_bits = " +
           std::to_string(engine.n_bits()));
    if (size > kMaxPlannerCounter) fail(where + "a cached empty search's library size above 2^62");
    if (!states.insert(state).second) fail(where + "a cached empty search's state appears twice");
  }
}

template <std::size_t W>
void Planner<W>::restore_caches(const Engine<W>& engine, const std::vector<State<W>>& commands, PlannerCaches<W> c) {
  check_caches(engine, c);
  if (!c.bound) {
    // A Planner that had not chosen: unbind this one too, dropping whatever it held (a Planner
    // that stepped before would otherwise keep its old binding and caches; the next choose binds).
    engine_ = nullptr;
    library_ = nullptr;
    commands_.clear();
    command_mask_.reset();
    cache_.clear();
    cache_limit_ = kMinCacheLimit;
    no_chain_.clear();
    return;
  }
  std::unordered_map<State<W>, std::size_t> no_chain;
  for (const auto& [state, size] : c.no_chain) no_chain.emplace(state, size);
  bind(engine, commands);
  for (auto& [id, sequence] : c.sequences) cache_.emplace(id, std::move(sequence));
  cache_limit_ = c.cache_limit;
  no_chain_ = std::move(no_chain);
}

template class Planner<64>;
template class Planner<256>;
template class Planner<1024>;

}  // namespace becca::agent
