// Two small index structures of the sequence library (sequence_library.hpp), kept in flat
// arrays so that adding or removing a sequence allocates nothing in the steady state (the
// node-based std::unordered_map and std::set they replace allocated and freed a node per
// entry and sent each lookup through a pointer):
//
//   - U64Map: 64-bit keys to 64-bit values, open addressing with linear probing and
//     backward-shift deletion (no tombstones). A key may be present several times (the
//     library's content hashes, where two different sequences can share a hash); the ids
//     map uses it with unique keys.
//   - WeightHeap: the library's eviction order, a binary min-heap of (weight, id) entries with
//     the heap position of every slot, so an entry is found, re-weighted or removed in
//     O(log n) without a search. Ids are unique, so the minimum is unique: the same entry an
//     ordered set of (weight, id) pairs would give first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "becca/core/state.hpp"

namespace becca::detail {

class U64Map {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // never a stored value

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  void clear() {
    entries_.clear();
    size_ = 0;
    mask_ = 0;
  }

  // Adds (key, value); value must not be kEmpty. A key already present is added again.
  void insert(std::uint64_t key, std::uint64_t value) {
    if ((size_ + 1) * 2 > entries_.size()) grow();
    std::size_t i = home(key);
    while (entries_[i].value != kEmpty) i = (i + 1) & mask_;
    entries_[i] = Entry{key, value};
    ++size_;
  }

  // The value of the first entry with `key` met along its probe run, or kEmpty.
  std::uint64_t find(std::uint64_t key) const {
    if (size_ == 0) return kEmpty;
    for (std::size_t i = home(key); entries_[i].value != kEmpty; i = (i + 1) & mask_)
      if (entries_[i].key == key) return entries_[i].value;
    return kEmpty;
  }

  // visit(value) for every entry with `key`; stops early when visit returns true. Returns
  // whether it stopped early.
  template <class Visit>
  bool find_each(std::uint64_t key, Visit&& visit) const {
    if (size_ == 0) return false;
    for (std::size_t i = home(key); entries_[i].value != kEmpty; i = (i + 1) & mask_)
      if (entries_[i].key == key && visit(entries_[i].value)) return true;
    return false;
  }

  // Replaces the value of the entry (key, old_value) by new_value. Returns whether it was found.
  bool replace(std::uint64_t key, std::uint64_t old_value, std::uint64_t new_value) {
    if (size_ == 0) return false;
    for (std::size_t i = home(key); entries_[i].value != kEmpty; i = (i + 1) & mask_)
      if (entries_[i].key == key && entries_[i].value == old_value) {
        entries_[i].value = new_value;
        return true;
      }
    return false;
  }

  // Removes the entry (key, value). Returns whether it was found.
  bool erase(std::uint64_t key, std::uint64_t value) {
    if (size_ == 0) return false;
    std::size_t i = home(key);
    while (entries_[i].value != kEmpty && !(entries_[i].key == key && entries_[i].value == value))
      i = (i + 1) & mask_;
    if (entries_[i].value == kEmpty) return false;
    // Backward shift: pull later entries of the run into the hole when their home position
    // does not lie (cyclically) between the hole and them.
    for (std::size_t j = (i + 1) & mask_; entries_[j].value != kEmpty; j = (j + 1) & mask_) {
      const std::size_t h = home(entries_[j].key);
      const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
      if (stays) continue;
      entries_[i] = entries_[j];
      i = j;
    }
    entries_[i].value = kEmpty;
    --size_;
    return true;
  }

 private:
  struct Entry {
    std::uint64_t key = 0;
    std::uint64_t value = kEmpty;
  };

  std::size_t home(std::uint64_t key) const { return static_cast<std::size_t>(mix64(key)) & mask_; }

  void grow() {
    std::vector<Entry> old;
    old.swap(entries_);
    const std::size_t capacity = old.empty() ? 16 : 2 * old.size();
    entries_.assign(capacity, Entry{});
    mask_ = capacity - 1;
    size_ = 0;
    for (const Entry& e : old)
      if (e.value != kEmpty) insert(e.key, e.value);
  }

  std::vector<Entry> entries_;  // a power of two long, at most half full
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

class WeightHeap {
 public:
  static constexpr std::size_t kAbsent = ~std::size_t{0};

  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  void clear() {
    heap_.clear();
    position_.clear();
  }

  // The slot of the entry with the lowest weight (ties: lowest id). Not on an empty heap.
  std::size_t top_slot() const { return heap_.front().slot; }

  // Adds `slot` with (weight, id). Slots are dense: slot must be at most one past the largest
  // slot given so far.
  void push(std::size_t slot, double weight, std::uint64_t id) {
    if (slot >= position_.size()) position_.resize(slot + 1, kAbsent);
    position_[slot] = heap_.size();
    heap_.push_back(Entry{weight, id, slot});
    sift_up(heap_.size() - 1);
  }

  // A new weight for `slot` (present).
  void update(std::size_t slot, double weight) {
    const std::size_t i = position_[slot];
    const double old = heap_[i].weight;
    heap_[i].weight = weight;
    if (weight < old) sift_up(i);
    else sift_down(i);
  }

  // Removes `slot` (present).
  void erase(std::size_t slot) {
    const std::size_t i = position_[slot];
    position_[slot] = kAbsent;
    const std::size_t last = heap_.size() - 1;
    if (i != last) {
      place(i, heap_[last]);
      heap_.pop_back();
      if (i > 0 && before(heap_[i], heap_[(i - 1) / 2])) sift_up(i);
      else sift_down(i);
    } else {
      heap_.pop_back();
    }
  }

  // The entry of slot `from` now belongs to slot `to` (the library moved the slot; `to` was
  // erased before).
  void move_slot(std::size_t from, std::size_t to) {
    const std::size_t i = position_[from];
    position_[from] = kAbsent;
    heap_[i].slot = to;
    position_[to] = i;
  }

 private:
  struct Entry {
    double weight;
    std::uint64_t id;
    std::size_t slot;
  };
  static bool before(const Entry& a, const Entry& b) {
    return a.weight < b.weight || (!(b.weight < a.weight) && a.id < b.id);
  }
  void place(std::size_t i, const Entry& e) {
    heap_[i] = e;
    position_[e.slot] = i;
  }
  void sift_up(std::size_t i) {
    const Entry e = heap_[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!before(e, heap_[parent])) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, e);
  }
  void sift_down(std::size_t i) {
    const Entry e = heap_[i];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], e)) break;
      place(i, heap_[child]);
      i = child;
    }
    place(i, e);
  }

  std::vector<Entry> heap_;
  std::vector<std::size_t> position_;  // slot -> index in heap_, or kAbsent
};

}  // namespace becca::detail
