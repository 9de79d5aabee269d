// The sequence library κ of the S-Learning Engine (paper II.B): stored state sequences with a
// weight each, queried for the sequences that begin with the current state and for those of
// them that contain a goal state (the plans, χ̂π).
//
// The rules (add / duplicates / reinforce / weaken / drop / capacity) are specified in
// docs/algorithm.md; each method below says which rule it carries.
//
// Storage (chosen for the hot query, "which first elements are subsets of this state"):
//   - arrays over dense slots 0..size()-1: one record per slot of the fields every query reads
//     for a match (id, weight, length, offset of its elements), the counters apart;
//   - first elements stored column-wise: column j holds word j of every first element, so a
//     scan reads word 0 of all sequences contiguously and touches the other words only for
//     the few that survive;
//   - elements 1.. of each sequence in one word arena (holes left by removals are compacted
//     when they make up half of it);
//   - stable ids mapped to slots; removal moves the last slot into the hole (swap-remove);
//   - exact duplicates found through a hash of the content; the id and hash maps and the
//     eviction order are flat arrays (flat_index.hpp), so an add allocates nothing once
//     they have grown;
//   - an inverted index: each sequence is listed under one set bit of its first element (the
//     bit that was rarest among first elements when it was added) or, if its first element is
//     empty, in a separate list. A sequence can only match a state that has its index bit set,
//     so a query verifies only the lists of the bits set in the state. The list entries carry
//     a copy of the first element so verification reads them sequentially.
// matching() uses the index when the lists it would verify are short compared with the
// library, and the scan otherwise; matching_scan() is the reference both are tested against.
//
// Not thread-safe for concurrent mutation; concurrent const calls are safe.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "becca/core/chain_search.hpp"
#include "becca/core/flat_index.hpp"
#include "becca/core/goal.hpp"
#include "becca/core/sort_runs.hpp"
#include "becca/core/state.hpp"

namespace becca {

// Longest sequence the library accepts, in states (bounds LearningParams::max_length).
inline constexpr std::size_t kMaxSequenceLength = 16;

// Bounds that keep every number representable everywhere it goes (files, int64 in numpy and
// Python): ids are below kMaxId = 2^63 - 1 (next_id <= kMaxId; at 10^9 new sequences a second
// that takes 292 years to reach), the counters saturate at kMaxCount = 2^63 - 1, and weights
// saturate at the largest finite double, so a weight never becomes inf and a saved library
// always loads again. Loading refuses files beyond these bounds.
inline constexpr std::uint64_t kMaxId = 0x7FFFFFFFFFFFFFFFull;
inline constexpr std::uint64_t kMaxCount = 0x7FFFFFFFFFFFFFFFull;
inline constexpr double kMaxWeight = std::numeric_limits<double>::max();

// a + b for weights, saturating at kMaxWeight instead of overflowing to inf.
inline double saturating_add(double a, double b) {
  const double sum = a + b;
  return sum > kMaxWeight ? kMaxWeight : sum;
}
// ++counter, saturating at kMaxCount.
inline void saturating_increment(std::uint64_t& counter) {
  if (counter < kMaxCount) ++counter;
}

// Parameters of the learning rules. The paper gives only N = 5; the weight rules are
// qualitative in the paper ("weighted more heavily", "decreased", "sufficiently weak that it
// is dropped"), so their values are this project's choices (docs/algorithm.md).
// Weights are unitless; only their ratios and the drop threshold matter.
struct LearningParams {
  // N: longest stored sequence, in states (paper II.B, Markov comparison: N = 5). 2..16.
  std::size_t max_length = 5;
  // Weight of a newly stored sequence (unitless). > 0.
  double initial_weight = 1.0;
  // Added to the weight on a success or when an identical sequence is added again
  // (unitless: one success counts as much as one first sighting). >= 0.
  double reinforce_amount = 1.0;
  // Multiplies the weight on a failed prediction (halve). In (0, 1).
  double weaken_factor = 0.5;
  // A weakened sequence whose weight falls below this is dropped (with the
  // other defaults a new sequence is dropped on its 3rd failure, 1 -> .5 -> .25 -> .125).
  // >= 0 and < initial_weight.
  double drop_threshold = 0.2;
  // Most sequences kept; 0 = unlimited. When full, adding a new sequence
  // first evicts the one with the lowest weight (ties: lowest id).
  std::size_t capacity = 0;

  // Throws std::invalid_argument naming the first invalid parameter.
  void validate() const {
    auto fail = [](const std::string& message) { throw std::invalid_argument(message); };
    if (max_length < 2 || max_length > kMaxSequenceLength)
      fail("max_length must be between 2 and " + std::to_string(kMaxSequenceLength) + ", got " +
           std::to_string(max_length));
    if (!(initial_weight > 0.0) || !std::isfinite(initial_weight))
      fail("initial_weight must be a finite number > 0, got " + std::to_string(initial_weight));
    if (!(reinforce_amount >= 0.0) || !std::isfinite(reinforce_amount))
      fail("reinforce_amount must be a finite number >= 0, got " + std::to_string(reinforce_amount));
    if (!(weaken_factor > 0.0 && weaken_factor < 1.0))
      fail("weaken_factor must be in (0, 1), got " + std::to_string(weaken_factor));
    if (!(drop_threshold >= 0.0 && drop_threshold < initial_weight))
      fail("drop_threshold must be >= 0 and < initial_weight (" + std::to_string(initial_weight) + "), got " +
           std::to_string(drop_threshold));
  }

  bool operator==(const LearningParams& o) const {
    return max_length == o.max_length && initial_weight == o.initial_weight &&
           reinforce_amount == o.reinforce_amount && weaken_factor == o.weaken_factor &&
           drop_threshold == o.drop_threshold && capacity == o.capacity;
  }
  bool operator!=(const LearningParams& o) const { return !(*this == o); }
};

// Weight and counters of one stored sequence.
struct SequenceInfo {
  std::uint64_t id = 0;
  std::size_t length = 0;      // number of states
  double weight = 0.0;
  std::uint64_t uses = 0;      // times an engine followed it as a plan
  std::uint64_t successes = 0; // times it was reinforced
  std::uint64_t failures = 0;  // times it was weakened
};

// A matching sequence as the Planner sees it.
template <std::size_t W>
struct Plan {
  std::uint64_t id = 0;
  // Index of the first element (>= 1) that satisfies the goal; for a sequence that does not
  // reach the goal (include_failures), length - 1: the horizon over which it predicts no goal.
  std::size_t steps_to_goal = 0;
  bool reaches_goal = false;
  double weight = 0.0;
  std::size_t length = 0;
  std::uint64_t uses = 0;
  std::uint64_t successes = 0;
  std::uint64_t failures = 0;
  State<W> next_state;  // element 1: the state the sequence predicts next
};

namespace detail {
template <std::size_t W>
class LibraryCodec;  // persistence.hpp: reads and writes the private storage
template <std::size_t W>
class ChainSearcher;  // chain_search.hpp: searches the private storage
template <std::size_t W>
struct PlanQuery;  // plan_choice.hpp: the one-pass plan choice's steps over the matches

inline unsigned lowest_set_bit(std::uint64_t word) {
#if defined(__GNUC__) || defined(__clang__)
  return static_cast<unsigned>(__builtin_ctzll(word));
#else
  unsigned bit = 0;
  while (!(word & 1u)) { word >>= 1; ++bit; }
  return bit;
#endif
}
}  // namespace detail

template <std::size_t W>
class SequenceLibrary {
  static_assert(W % 64 == 0, "state width must be a multiple of 64");

 public:
  using Id = std::uint64_t;
  static constexpr std::size_t kWords = kWordsPerState<W>;

  // n_bits: bits in use (1..W); states with a bit set at or above n_bits are rejected.
  // Throws std::invalid_argument on a bad parameter or n_bits.
  explicit SequenceLibrary(LearningParams params = {}, std::size_t n_bits = W)
      : params_(params), n_bits_(n_bits), buckets_(W + 1), bit_count_(W, 0), later_bit_count_(W, 0) {
    params_.validate();
    if (n_bits < 1 || n_bits > W)
      throw std::invalid_argument("n_bits must be between 1 and " + std::to_string(W) + ", got " +
                                  std::to_string(n_bits));
  }

  const LearningParams& params() const { return params_; }
  std::size_t n_bits() const { return n_bits_; }
  std::size_t max_length() const { return params_.max_length; }
  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }
  // The id the next new sequence will get (ids start at 0 and are never reused).
  Id next_id() const { return next_id_; }

  // What add() did: the id of the sequence, and whether it is new (false: an identical
  // sequence was stored already and was reinforced). Converts to the id.
  struct Added {
    Id id;
    bool inserted;
    operator Id() const { return id; }
  };

  // Stores `states` (oldest first). If an identical sequence is present, reinforces its weight
  // by reinforce_amount (counters unchanged) and returns its id; otherwise stores a new
  // sequence with initial_weight, first evicting the lowest-weight sequence (ties: lowest id)
  // if the library is at capacity. Weights saturate at kMaxWeight. Throws
  // std::invalid_argument unless 2 <= count <= max_length and every state fits in n_bits, and
  // std::overflow_error once next_id has reached kMaxId.
  Added add(const State<W>* states, std::size_t count) {
    if (count < 2 || count > params_.max_length)
      throw std::invalid_argument("a sequence needs 2 to " + std::to_string(params_.max_length) +
                                  " states (max_length), got " + std::to_string(count));
    std::vector<std::uint64_t> words(count * kWords);
    for (std::size_t i = 0; i < count; ++i) {
      if (!fits_in<W>(states[i], n_bits_))
        throw std::invalid_argument("state " + std::to_string(i) + " has a bit set at or above n_bits = " +
                                    std::to_string(n_bits_));
      const auto w = to_words<W>(states[i]);
      std::copy(w.begin(), w.end(), words.begin() + i * kWords);
    }
    return add_words(words.data(), count);
  }
  Added add(const std::vector<State<W>>& states) { return add(states.data(), states.size()); }

  // Ids of the sequences whose first element is a subset of `state`, ascending.
  std::vector<Id> matching(const State<W>& state) const { return matching_impl(state, Strategy::automatic); }
  // How many sequences matching(state) would list (no sort, no list).
  std::size_t count_matching(const State<W>& state) const {
    const auto state_words = to_words<W>(state);
    thread_local std::vector<std::size_t> slots;  // a call runs on one thread and calls nothing
    slots.clear();
    matching_slots(state_words.data(), Strategy::automatic, slots);
    return slots.size();
  }
  // The same through a linear scan of all first elements (the reference implementation).
  std::vector<Id> matching_scan(const State<W>& state) const { return matching_impl(state, Strategy::scan); }
  // The same through the inverted index only.
  std::vector<Id> matching_indexed(const State<W>& state) const { return matching_impl(state, Strategy::index); }

  // The matching sequences that contain a goal element after their first, as plans with
  // steps_to_goal = the index of the first such element; with include_failures also the
  // matching sequences without one (reaches_goal = false, steps_to_goal = length - 1).
  // Ascending id.
  std::vector<Plan<W>> plans(const State<W>& state, const Goal<W>& goal, bool include_failures = false) const {
    std::vector<Plan<W>> out;
    visit_matches(state, goal, [&](std::size_t slot, std::size_t steps) {
      if (steps == 0 && !include_failures) return;
      const SlotRecord& r = records_[slot];
      const std::size_t length = r.length;
      Plan<W> plan;
      plan.id = r.id;
      plan.reaches_goal = steps != 0;
      plan.steps_to_goal = steps != 0 ? steps : length - 1;
      plan.weight = r.weight;
      plan.length = length;
      plan.uses = uses_[slot];
      plan.successes = successes_[slot];
      plan.failures = failures_[slot];
      plan.next_state = from_words<W>(rest_element(slot, 1));
      out.push_back(std::move(plan));
    });
    return out;
  }

  // Whether a sequence whose first element is a subset of `state` has a goal element at an
  // index 1 .. max_steps - 1: whether plans(state, goal) holds a plan with steps_to_goal <
  // max_steps. Stops at the first; sorts nothing and reads no id, so it costs less than a
  // pass over the plans.
  bool has_plan_within(const State<W>& state, const Goal<W>& goal, std::size_t max_steps) const {
    std::vector<std::size_t> slots;
    matching_slots_of(state, slots);
    return has_plan_within(slots, goal, max_steps);
  }

  // Chained plans from `state` to `goal` (chain_search.hpp, docs/algorithm.md "Chained
  // plans"), best first; each expansion uses the indexed matching of its junction. Throws
  // std::invalid_argument for a bad limit.
  std::vector<Chain<W>> chains(const State<W>& state, const Goal<W>& goal, const ChainLimits& limits = {},
                               ChainSearchStats* stats = nullptr) const {
    return detail::ChainSearcher<W>::run(*this, state, goal, limits, stats);
  }

  // Success rule: weight += reinforce_amount, successes += 1. Throws std::out_of_range for an
  // unknown id.
  void reinforce(Id id) {
    const std::size_t slot = slot_of(id);
    set_weight(slot, saturating_add(records_[slot].weight, params_.reinforce_amount));
    saturating_increment(successes_[slot]);
  }

  // Failure rule: weight *= weaken_factor, failures += 1; a sequence whose weight falls below
  // drop_threshold is removed. Returns whether it is still present. Throws std::out_of_range.
  bool weaken(Id id) {
    const std::size_t slot = slot_of(id);
    set_weight(slot, records_[slot].weight * params_.weaken_factor);
    saturating_increment(failures_[slot]);
    if (records_[slot].weight < params_.drop_threshold) {
      erase_slot(slot);
      return false;
    }
    return true;
  }

  // Counts one more use as a plan (the engine's follow()). Throws std::out_of_range.
  void record_use(Id id) { saturating_increment(uses_[slot_of(id)]); }

  // Throws std::out_of_range for an unknown id.
  void remove(Id id) { erase_slot(slot_of(id)); }

  // Removes every sequence that lies within a view: its first element a subset of `first` and
  // each later element a subset of `rest` (the windows recorded over that recording view).
  // Returns how many were removed. O(size x length x W/64).
  std::size_t remove_within(const State<W>& first, const State<W>& rest) {
    const auto first_words = to_words<W>(first);
    const auto rest_words = to_words<W>(rest);
    std::vector<Id> doomed;
    std::uint64_t element[kWords];
    for (std::size_t slot = 0; slot < size(); ++slot) {
      first_element(slot, element);
      bool within = true;
      for (std::size_t j = 0; j < kWords && within; ++j) within = (element[j] & ~first_words[j]) == 0;
      for (std::size_t i = 1; i < records_[slot].length && within; ++i) {
        const std::uint64_t* later = rest_element(slot, i);
        for (std::size_t j = 0; j < kWords && within; ++j) within = (later[j] & ~rest_words[j]) == 0;
      }
      if (within) doomed.push_back(records_[slot].id);
    }
    for (Id id : doomed) remove(id);
    return doomed.size();
  }

  bool contains(Id id) const { return slot_by_id_.find(id) != detail::U64Map::kEmpty; }

  // All ids, ascending.
  std::vector<Id> ids() const {
    std::vector<Id> out;
    out.reserve(size());
    for (const SlotRecord& record : records_) out.push_back(record.id);
    std::sort(out.begin(), out.end());
    return out;
  }

  // The states of a sequence, oldest first. Throws std::out_of_range.
  std::vector<State<W>> sequence(Id id) const {
    const std::size_t slot = slot_of(id);
    std::vector<State<W>> out;
    out.reserve(records_[slot].length);
    std::uint64_t first[kWords];
    first_element(slot, first);
    out.push_back(from_words<W>(first));
    for (std::size_t i = 1; i < records_[slot].length; ++i) out.push_back(from_words<W>(rest_element(slot, i)));
    return out;
  }

  // False when no stored sequence can have an element after its first that satisfies `goal`:
  // every mask has a bit that no such element has (counted per bit, so true only means
  // "maybe"). O(bits of the goal's masks). A chain search toward such a goal ends at once
  // (chain_search.hpp).
  bool may_reach(const Goal<W>& goal) const {
    for (std::size_t m = 0; m < goal.size(); ++m) {
      const std::uint64_t* mask = goal.mask_words(m);
      bool every_bit = true;
      for (std::size_t j = 0; j < kWords && every_bit; ++j)
        for (std::uint64_t word = mask[j]; word && every_bit; word &= word - 1)
          every_bit = later_bit_count_[64 * j + detail::lowest_set_bit(word)] != 0;
      if (every_bit) return true;
    }
    return false;
  }

  // Throws std::out_of_range.
  SequenceInfo info(Id id) const { return info_at(slot_of(id)); }
  double weight(Id id) const { return records_[slot_of(id)].weight; }

  // Removes every sequence. Ids are still never reused.
  void clear() {
    for_each_slot_array([](auto& array) { array.clear(); });
    rest_.clear();
    rest_garbage_ = 0;
    slot_by_id_.clear();
    by_hash_.clear();
    by_weight_.clear();
    for (auto& bucket : buckets_) bucket.clear();
    std::fill(bit_count_.begin(), bit_count_.end(), 0u);
    std::fill(later_bit_count_.begin(), later_bit_count_.end(), 0u);
  }

 private:
  friend class detail::LibraryCodec<W>;
  friend class detail::ChainSearcher<W>;
  friend struct detail::PlanQuery<W>;
  enum class Strategy { automatic, scan, index };

  // The per-slot fields a query reads for every match, together: one aligned 32-byte record
  // sits in one cache line, where four separate arrays cost four lines per match.
  struct alignas(32) SlotRecord {
    Id id;
    double weight;
    std::size_t length;       // states
    std::size_t rest_offset;  // where the sequence's block starts in rest_ (see rest_)
  };

  struct IndexEntry {
    std::uint64_t first[kWords];  // copy of the first element, read sequentially on a query
    std::size_t slot;
  };

  std::size_t slot_of(Id id) const {
    const std::uint64_t slot = slot_by_id_.find(id);
    if (slot == detail::U64Map::kEmpty)
      throw std::out_of_range("no sequence with id " + std::to_string(id) + " in the library");
    return static_cast<std::size_t>(slot);
  }

  SequenceInfo info_at(std::size_t slot) const {
    const SlotRecord& r = records_[slot];
    return SequenceInfo{r.id, r.length, r.weight, uses_[slot], successes_[slot], failures_[slot]};
  }

  static constexpr std::size_t kPrefetchFields = 16, kPrefetchElements = 8;
  void prefetch_record(std::size_t slot) const { detail::prefetch(records_.data() + slot); }
  void prefetch_fields(std::size_t slot) const { prefetch_record(slot); }
  // The union of the later elements and element 1: what every match reads there.
  void prefetch_elements(std::size_t slot) const {
    const std::uint64_t* block = rest_.data() + records_[slot].rest_offset;
    detail::prefetch(block);
    if constexpr (2 * kWords > 8) detail::prefetch(block + 2 * kWords - 1);  // past one cache line
  }

  // Element i (1 <= i < length) of the sequence in `slot`, as kWords words.
  const std::uint64_t* rest_element(std::size_t slot, std::size_t i) const {
    return rest_.data() + records_[slot].rest_offset + i * kWords;
  }
  // The union of elements 1.. of the sequence in `slot` (slot_may_reach, count_later_bits).
  const std::uint64_t* later_union(std::size_t slot) const { return rest_.data() + records_[slot].rest_offset; }
  // What plans(state, goal, true) gives over `slots` (matching_slots_of's list, sorted here in
  // place), field by field, without building the Plan objects: visit(id, reaches_goal,
  // steps_to_goal, weight, element 1 as kWordsPerState<W> words) for every slot, ascending id
  // (plan_choice.hpp's one-pass choice).
  template <class Visit>
  void visit_plans_in(std::vector<std::size_t>& slots, const Goal<W>& goal, Visit&& visit) const {
    visit_matches_in(slots, goal, [&](std::size_t slot, std::size_t steps) {
      const SlotRecord& r = records_[slot];
      visit(r.id, steps != 0, steps != 0 ? steps : r.length - 1, r.weight, rest_element(slot, 1));
    });
  }

  // Replaces `slots` with the slots of the sequences whose first element is a subset of
  // `state`, in no particular order.
  void matching_slots_of(const State<W>& state, std::vector<std::size_t>& slots) const {
    const auto state_words = to_words<W>(state);
    slots.clear();
    matching_slots(state_words.data(), Strategy::automatic, slots);
  }

  // has_plan_within over `slots`, matching_slots_of's list.
  bool has_plan_within(const std::vector<std::size_t>& slots, const Goal<W>& goal, std::size_t max_steps) const {
    if (max_steps < 2 || !may_reach(goal)) return false;
    const std::size_t n = slots.size();
    for (std::size_t k = 0; k < n; ++k) {
      if (k + kPrefetchFields < n) prefetch_fields(slots[k + kPrefetchFields]);
      if (k + kPrefetchElements < n) prefetch_elements(slots[k + kPrefetchElements]);
      const std::size_t slot = slots[k];
      if (goal_index(slot, goal, std::min<std::size_t>(records_[slot].length, max_steps)) != 0) return true;
    }
    return false;
  }

  // Index (>= 1, < end) of the first element of the sequence in `slot` after its first that
  // satisfies `goal`, or 0.
  std::size_t goal_index(std::size_t slot, const Goal<W>& goal, std::size_t end) const {
    if (!slot_may_reach(slot, goal)) return 0;
    for (std::size_t i = 1; i < end; ++i)
      if (goal.satisfied_words(rest_element(slot, i))) return i;
    return 0;
  }

  void first_element(std::size_t slot, std::uint64_t* out) const {
    for (std::size_t j = 0; j < kWords; ++j) out[j] = first_[j][slot];
  }

  // Hash of a sequence given as `length` consecutive states of kWords words.
  static std::uint64_t content_hash(const std::uint64_t* words, std::size_t length) {
    std::uint64_t h = mix64(length);
    for (std::size_t k = 0; k < length * kWords; ++k) h = mix64(h ^ words[k]) + k;
    return h;
  }

  bool same_content(std::size_t slot, const std::uint64_t* words, std::size_t length) const {
    if (records_[slot].length != length) return false;
    for (std::size_t j = 0; j < kWords; ++j)
      if (first_[j][slot] != words[j]) return false;
    return std::equal(words + kWords, words + length * kWords, rest_element(slot, 1));
  }

  // Slot of a stored sequence identical to `words`, or size() if none.
  std::size_t find_identical(const std::uint64_t* words, std::size_t length, std::uint64_t hash) const {
    std::size_t found = size();
    by_hash_.find_each(hash, [&](std::uint64_t slot) {
      if (!same_content(static_cast<std::size_t>(slot), words, length)) return false;
      found = static_cast<std::size_t>(slot);
      return true;
    });
    return found;
  }

  Added add_words(const std::uint64_t* words, std::size_t length) {
    const std::uint64_t hash = content_hash(words, length);
    const std::size_t existing = find_identical(words, length, hash);
    if (existing != size()) {
      set_weight(existing, saturating_add(records_[existing].weight, params_.reinforce_amount));
      return {records_[existing].id, false};
    }
    if (next_id_ >= kMaxId)
      throw std::overflow_error("the library has issued every id up to " + std::to_string(kMaxId) +
                                "; no new sequence can be stored");
    if (params_.capacity != 0 && size() >= params_.capacity) evict_weakest();
    const Id id = next_id_++;
    insert(id, words, length, params_.initial_weight, SequenceInfo{}, hash);
    return {id, true};
  }

  // Appends a slot; no duplicate or capacity check (callers do them).
  void insert(Id id, const std::uint64_t* words, std::size_t length, double weight, const SequenceInfo& counters,
              std::uint64_t hash) {
    const std::size_t slot = size();
    records_.push_back(SlotRecord{id, weight, length, rest_.size()});
    uses_.push_back(counters.uses);
    successes_.push_back(counters.successes);
    failures_.push_back(counters.failures);
    hashes_.push_back(hash);
    for (std::size_t j = 0; j < kWords; ++j) first_[j].push_back(words[j]);
    StateWords<W> later{};
    for (std::size_t j = 0; j < kWords; ++j)
      for (std::size_t i = 1; i < length; ++i) later[j] |= words[i * kWords + j];
    rest_.insert(rest_.end(), later.begin(), later.end());
    rest_.insert(rest_.end(), words + kWords, words + length * kWords);
    count_later_bits(slot, true);
    slot_by_id_.insert(id, slot);
    by_hash_.insert(hash, slot);
    index_insert(slot, words);
    if (params_.capacity != 0) by_weight_.push(slot, weight, id);
  }

  // Every change of a stored weight goes through here, so the eviction order stays current.
  void set_weight(std::size_t slot, double weight) {
    if (params_.capacity != 0 && weight != records_[slot].weight) by_weight_.update(slot, weight);
    records_[slot].weight = weight;
  }

  // The lowest weight, ties the lowest id: the top of the (weight, id) heap, kept only for a
  // bounded library (capacity != 0), so an eviction costs O(log n) instead of a scan over
  // every slot.
  void evict_weakest() { erase_slot(by_weight_.top_slot()); }

  // False when no goal mask is contained in the union of the elements after the first of the
  // sequence in `slot` (then none of those elements satisfies the goal); a quick test before
  // the per-element goal checks, reading one word per W/64 bits instead of the elements.
  bool slot_may_reach(std::size_t slot, const Goal<W>& goal) const {
    for (std::size_t m = 0; m < goal.size(); ++m) {
      const std::uint64_t* mask = goal.mask_words(m);
      bool contained = true;
      const std::uint64_t* later = later_union(slot);
      for (std::size_t j = 0; j < kWords && contained; ++j) contained = (mask[j] & ~later[j]) == 0;
      if (contained) return true;
    }
    return false;
  }

  void erase_slot(std::size_t slot) {
    const Id id = records_[slot].id;
    if (params_.capacity != 0) by_weight_.erase(slot);
    slot_by_id_.erase(id, slot);
    by_hash_.erase(hashes_[slot], slot);
    index_erase(slot);
    count_later_bits(slot, false);
    rest_garbage_ += records_[slot].length * kWords;

    const std::size_t last = size() - 1;
    if (slot != last) {  // move the last slot into the hole
      for_each_slot_array([&](auto& array) { array[slot] = array[last]; });
      buckets_[bucket_of_[slot]][pos_in_bucket_[slot]].slot = slot;
      slot_by_id_.replace(records_[slot].id, last, slot);
      by_hash_.replace(hashes_[slot], last, slot);
      if (params_.capacity != 0) by_weight_.move_slot(last, slot);
    }
    for_each_slot_array([](auto& array) { array.pop_back(); });

    // Compact once holes are half the arena (amortised O(1) per removal); small arenas are
    // left alone.
    if (rest_garbage_ > 4096 && rest_garbage_ * 2 > rest_.size()) compact_rest();
  }

  void compact_rest() {
    std::vector<std::uint64_t> packed;
    packed.reserve(rest_.size() - rest_garbage_);
    for (std::size_t slot = 0; slot < size(); ++slot) {
      const std::size_t begin = records_[slot].rest_offset;
      records_[slot].rest_offset = packed.size();
      packed.insert(packed.end(), rest_.begin() + begin, rest_.begin() + begin + records_[slot].length * kWords);
    }
    rest_.swap(packed);
    rest_garbage_ = 0;
  }

  // Lists the new slot under the set bit of its first element that is rarest among the first
  // elements stored so far (ties: lowest bit), or under the empty-first list.
  void index_insert(std::size_t slot, const std::uint64_t* first) {
    std::size_t bucket = W;  // W = the list of empty first elements
    std::uint32_t rarest = 0;
    for (std::size_t j = 0; j < kWords; ++j) {
      for (std::uint64_t word = first[j]; word; word &= word - 1) {
        const std::size_t bit = 64 * j + detail::lowest_set_bit(word);
        if (bucket == W || bit_count_[bit] < rarest) {
          bucket = bit;
          rarest = bit_count_[bit];
        }
        ++bit_count_[bit];
      }
    }
    IndexEntry entry;
    std::copy(first, first + kWords, entry.first);
    entry.slot = slot;
    bucket_of_.push_back(static_cast<std::uint32_t>(bucket));
    pos_in_bucket_.push_back(buckets_[bucket].size());
    buckets_[bucket].push_back(entry);
  }

  void index_erase(std::size_t slot) {
    auto& bucket = buckets_[bucket_of_[slot]];
    const std::size_t pos = pos_in_bucket_[slot];
    for (std::size_t j = 0; j < kWords; ++j)
      for (std::uint64_t word = bucket[pos].first[j]; word; word &= word - 1)
        --bit_count_[64 * j + detail::lowest_set_bit(word)];
    if (pos + 1 != bucket.size()) {
      bucket[pos] = bucket.back();
      pos_in_bucket_[bucket[pos].slot] = pos;
    }
    bucket.pop_back();
  }

  // Counts (add) or uncounts the bits set in some element after the first of `slot` in
  // later_bit_count_.
  void count_later_bits(std::size_t slot, bool add) {
    const std::uint64_t* later = later_union(slot);
    for (std::size_t j = 0; j < kWords; ++j) {
      for (std::uint64_t any = later[j]; any; any &= any - 1) {
        std::uint32_t& count = later_bit_count_[64 * j + detail::lowest_set_bit(any)];
        count = add ? count + 1 : count - 1;
      }
    }
  }

  void sort_slots_by_id(std::vector<std::size_t>& slots) const {
    // Buffers kept between calls on a thread (a call runs on one thread and calls nothing),
    // reached through references: each use of a thread_local in a shared library is a call.
    using Keyed = std::vector<std::pair<Id, std::size_t>>;
    thread_local std::pair<Keyed, Keyed> buffers;
    Keyed& keyed = buffers.first;
    Keyed& scratch = buffers.second;
    const std::size_t n = slots.size();
    keyed.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (k + kPrefetchFields < n) prefetch_record(slots[k + kPrefetchFields]);  // the sort reads only the id
      keyed[k] = {records_[slots[k]].id, slots[k]};
    }
    detail::sort_runs_by_key(keyed, scratch, [](const std::pair<Id, std::size_t>& p) { return p.first; });
    for (std::size_t i = 0; i < keyed.size(); ++i) slots[i] = keyed[i].second;
  }

  // visit(slot, index of the first goal element after the first, or 0) for each sequence
  // whose first element is a subset of `state`, ascending id.
  template <class Visit>
  void visit_matches(const State<W>& state, const Goal<W>& goal, Visit&& visit) const {
    std::vector<std::size_t> slots;
    matching_slots_of(state, slots);
    visit_matches_in(slots, goal, visit);
  }

  // The same over `slots` (matching_slots_of's list; sorted here, in place).
  template <class Visit>
  void visit_matches_in(std::vector<std::size_t>& slots, const Goal<W>& goal, Visit&& visit) const {
    sort_slots_by_id(slots);
    // When no stored sequence has every bit of a goal mask after its first element, no match
    // reaches the goal: the per-element goal checks are skipped (the same answers, cheaper).
    const bool reachable = may_reach(goal);
    const std::size_t n = slots.size();
    for (std::size_t k = 0; k < n; ++k) {
      // The slots are in id order, scattered over the arrays: ask for the memory of the ones
      // a few iterations ahead (the per-slot fields first, the elements once their offset is
      // near). Only speed depends on it.
      if (k + kPrefetchFields < n) prefetch_fields(slots[k + kPrefetchFields]);
      if (k + kPrefetchElements < n) prefetch_elements(slots[k + kPrefetchElements]);
      const std::size_t slot = slots[k];
      visit(slot, reachable ? goal_index(slot, goal, records_[slot].length) : 0);
    }
  }

  std::vector<Id> matching_impl(const State<W>& state, Strategy strategy) const {
    const auto state_words = to_words<W>(state);
    std::vector<std::size_t> slots;
    matching_slots(state_words.data(), strategy, slots);
    std::vector<Id> out;
    out.reserve(slots.size());
    for (const std::size_t slot : slots) out.push_back(records_[slot].id);
    std::sort(out.begin(), out.end());
    return out;
  }

  // Appends the slots whose first element is a subset of `state` (in no particular order).
  // With `reads`, adds the query's cost in the units of the choice below (index entries x
  // (kWords + 1), or kIndexAdvantage x the sequences scanned); with Strategy::automatic only.
  void matching_slots(const std::uint64_t* state, Strategy strategy, std::vector<std::size_t>& out,
                      std::size_t* reads = nullptr) const {
    if (strategy == Strategy::automatic) {
      // An index entry costs about kWords + 1 words read, a scanned sequence about one (most
      // fail on word 0); take the index when it reads less. See docs/algorithm.md.
      std::size_t candidates = buckets_[W].size();
      for (std::size_t j = 0; j < kWords; ++j)
        for (std::uint64_t word = state[j]; word; word &= word - 1)
          candidates += buckets_[64 * j + detail::lowest_set_bit(word)].size();
      const std::size_t index_reads = candidates * (kWords + 1), scan_reads = kIndexAdvantage * size();
      strategy = index_reads <= scan_reads ? Strategy::index : Strategy::scan;
      if (reads) *reads += std::min(index_reads, scan_reads);
    }
    if (strategy == Strategy::scan) {
      scan_slots(state, out);
    } else {
      verify_bucket(buckets_[W], state, out);
      for (std::size_t j = 0; j < kWords; ++j)
        for (std::uint64_t word = state[j]; word; word &= word - 1)
          verify_bucket(buckets_[64 * j + detail::lowest_set_bit(word)], state, out);
    }
  }

  void scan_slots(const std::uint64_t* state, std::vector<std::size_t>& out) const {
    // Blocks of 64 slots: a branch-free pass over column 0 marks the survivors in one word,
    // then each further column is read only at the survivors.
    const std::size_t n = size();
    const std::uint64_t* column0 = first_[0].data();
    const std::uint64_t outside0 = ~state[0];
    for (std::size_t base = 0; base < n; base += 64) {
      const std::size_t count = std::min<std::size_t>(64, n - base);
      std::uint64_t alive = 0;
      for (std::size_t i = 0; i < count; ++i)
        alive |= static_cast<std::uint64_t>((column0[base + i] & outside0) == 0) << i;
      for (std::size_t j = 1; j < kWords && alive; ++j) {
        const std::uint64_t* column = first_[j].data() + base;
        const std::uint64_t outside = ~state[j];
        for (std::uint64_t rest = alive; rest; rest &= rest - 1) {
          const unsigned i = detail::lowest_set_bit(rest);
          if (column[i] & outside) alive &= ~(std::uint64_t{1} << i);
        }
      }
      for (; alive; alive &= alive - 1) out.push_back(base + detail::lowest_set_bit(alive));
    }
  }

  static void verify_bucket(const std::vector<IndexEntry>& bucket, const std::uint64_t* state,
                            std::vector<std::size_t>& out) {
    if constexpr (kWords > 4) {  // wide states: most entries fail on their first words
      for (const IndexEntry& entry : bucket)
        if (words_subset(entry.first, state, kWords)) out.push_back(entry.slot);
      return;
    }
    // Without a branch per entry (about one candidate in ten matches, at random): every slot is
    // written, and the end of the list moves past it only when the entry matches.
    const std::size_t base = out.size();
    out.resize(base + bucket.size());
    std::size_t* end = out.data() + base;
    for (const IndexEntry& entry : bucket) {
      std::uint64_t outside = 0;
      for (std::size_t j = 0; j < kWords; ++j) outside |= entry.first[j] & ~state[j];
      *end = entry.slot;
      end += outside == 0;
    }
    out.resize(static_cast<std::size_t>(end - out.data()));
  }

  // How many index-entry words cost as much as one scanned sequence. A rough figure from
  // probes on the development machine (W = 256, 2 * 10^5 random sequences): the index won
  // while its candidates were up to about half the library, the scan beyond (docs/algorithm.md,
  // "Matching"). Only speed depends on it, never the result.
  static constexpr std::size_t kIndexAdvantage = 3;

  LearningParams params_;
  std::size_t n_bits_;
  Id next_id_ = 0;

  // Per slot: every array below up to first_, and bucket_of_ and
  // pos_in_bucket_, has one entry per slot. for_each_slot_array lists them, for the
  // operations that treat them all alike (clear, swap-remove); insert() gives each its value.
  std::vector<SlotRecord> records_;  // id, weight, length, where its block starts in rest_
  std::vector<std::uint64_t> uses_, successes_, failures_;
  std::vector<std::uint64_t> hashes_;
  std::array<std::vector<std::uint64_t>, kWords> first_;  // first_[j][slot] = word j of the first element

  // One block per sequence, at its rest_offset: the union of its elements 1.. (kWords words),
  // then elements 1..length-1. A match reads the union (slot_may_reach) and element 1 (its
  // command) together, one cache line where a separate array of unions cost one more.
  std::vector<std::uint64_t> rest_;
  std::size_t rest_garbage_ = 0;     // words of rest_ no sequence uses any more

  detail::U64Map slot_by_id_;  // id -> slot
  detail::U64Map by_hash_;     // content hash -> slot (a hash may repeat)
  // (weight, id) of every slot: the eviction order (only when capacity != 0).
  detail::WeightHeap by_weight_;

  // Inverted index: buckets_[b] lists sequences indexed under bit b; buckets_[W] those with
  // an empty first element.
  std::vector<std::vector<IndexEntry>> buckets_;
  std::vector<std::uint32_t> bit_count_;      // first elements with bit b set
  std::vector<std::uint32_t> later_bit_count_;  // sequences with bit b set after their first element (may_reach)
  std::vector<std::uint32_t> bucket_of_;      // per slot
  std::vector<std::size_t> pos_in_bucket_;    // per slot

  template <class F>
  void for_each_slot_array(F&& f) {
    f(records_);
    f(uses_);
    f(successes_);
    f(failures_);
    f(hashes_);
    for (auto& column : first_) f(column);
    f(bucket_of_);
    f(pos_in_bucket_);
  }
};

extern template class SequenceLibrary<64>;
extern template class SequenceLibrary<256>;
extern template class SequenceLibrary<1024>;

}  // namespace becca
