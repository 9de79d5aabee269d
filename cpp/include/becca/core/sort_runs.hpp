// Sorting a matching query's slots by id (sequence_library.hpp, chain_search.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace becca {
namespace detail {

// Sorts items with distinct keys (key(item)) by key. A matching query lists its slots bucket
// by bucket, each bucket mostly in insertion (= id) order, so the input is a few ascending
// runs: they are merged pairwise (O(n log runs)); an input of many short runs is sorted.
// With distinct keys the order is the one std::sort gives.
template <class T, class Key>
void sort_runs_by_key(std::vector<T>& items, std::vector<T>& scratch, Key key) {
  const std::size_t n = items.size();
  auto by_key = [&key](const T& a, const T& b) { return key(a) < key(b); };
  // The run boundaries, kept between calls on a thread (a query sorts at every step; only
  // speed depends on it), reached through one reference.
  thread_local std::vector<std::size_t> thread_bounds;
  std::vector<std::size_t>& bounds = thread_bounds;
  bounds.assign(1, 0);
  for (std::size_t i = 1; i < n; ++i)
    if (by_key(items[i], items[i - 1])) bounds.push_back(i);
  if (bounds.size() == 1) return;
  if (bounds.size() > 16 && bounds.size() * 8 > n) {
    std::sort(items.begin(), items.end(), by_key);
    return;
  }
  bounds.push_back(n);
  scratch.resize(n);
  while (bounds.size() > 2) {
    // Merge runs r and r + 1 into scratch; the merged boundaries are written over the ones
    // already read (position w <= r / 2 + 1, before the next pair's first boundary r + 2).
    std::size_t w = 1;
    std::size_t r = 0;
    for (; r + 2 < bounds.size(); r += 2) {
      std::merge(items.begin() + bounds[r], items.begin() + bounds[r + 1], items.begin() + bounds[r + 1],
                 items.begin() + bounds[r + 2], scratch.begin() + bounds[r], by_key);
      bounds[w++] = bounds[r + 2];
    }
    if (r + 1 < bounds.size()) {  // an odd run left: copied as it is
      std::copy(items.begin() + bounds[r], items.begin() + bounds[r + 1], scratch.begin() + bounds[r]);
      bounds[w++] = bounds[r + 1];
    }
    bounds.resize(w);
    items.swap(scratch);
  }
}
}  // namespace detail
}  // namespace becca
