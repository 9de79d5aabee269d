// The Python SequenceLibrary and Engine objects: a ByWidth variant of the C++ object at the
// width that carries n_bits, with the mutex that guards it. The methods are bound once, as
// generic lambdas over the variant (bind_library.cpp, bind_engine.cpp, bind_persistence.cpp).
//
// Threads: each library (or engine, which owns its library) has one mutex, held for every
// access, so two Python threads never touch it at once. Calls that can take long over a big
// library release the GIL and then take the mutex; short ones take it with Locked, which
// never waits with the GIL held. So the two locks cannot deadlock and a busy object never
// stalls the other Python threads.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <utility>
#include <variant>

#include "becca/core/engine.hpp"
#include "becca/core/sequence_library.hpp"
#include "common.hpp"

namespace becca_bindings {

// A library owned by `owner` (a Guarded library or engine), sharing its mutex. An engine's
// library view keeps the engine alive.
template <std::size_t W>
struct LibraryView {
  std::shared_ptr<void> owner;
  becca::SequenceLibrary<W>* library;
  std::mutex* mutex;
};

struct PyLibrary {
  ByWidth<LibraryView> view;

  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), view);
  }
  std::size_t n_bits() const {
    return visit([](const auto& v) { return v.library->n_bits(); });
  }
  becca::LearningParams params() const {
    return visit([](const auto& v) { return v.library->params(); });
  }
};

template <std::size_t W>
std::shared_ptr<PyLibrary> wrap_library(becca::SequenceLibrary<W> library) {
  auto owner = std::make_shared<Guarded<becca::SequenceLibrary<W>>>(std::move(library));
  LibraryView<W> view{owner, &owner->value, &owner->mutex};
  return std::make_shared<PyLibrary>(PyLibrary{std::move(view)});
}

// An engine owned by `owner` (a Guarded engine, or the C++ Agent holding one), sharing its
// mutex: a bc.Engine made by Python owns its engine; bc.Agent's engine is a view of the C++
// Agent's, which it keeps alive and whose lock it shares (bind_agent.cpp).
template <std::size_t W>
struct EngineSlot {
  std::shared_ptr<void> owner;
  becca::Engine<W>* engine_ptr;
  std::mutex* mutex_ptr;
  becca::Engine<W>& engine() const { return *engine_ptr; }
  std::mutex& mutex() const { return *mutex_ptr; }
};

struct PyEngine {
  ByWidth<EngineSlot> slot;

  // `f` gets a copy of the slot, taken with the GIL held: a call that releases the GIL keeps
  // the engine and its mutex alive even if the slot is repointed meanwhile (NativeAgent's
  // engine setter makes the engine it is given a view of the agent's).
  template <class F>
  decltype(auto) visit(F&& f) const {
    ByWidth<EngineSlot> held = slot;
    return std::visit(std::forward<F>(f), held);
  }
  std::size_t n_bits() const {
    return visit([](const auto& s) { return s.engine().n_bits(); });
  }
};

template <std::size_t W>
std::shared_ptr<PyEngine> wrap_engine(becca::Engine<W> engine) {
  auto owner = std::make_shared<Guarded<becca::Engine<W>>>(std::move(engine));
  EngineSlot<W> slot{owner, &owner->value, &owner->mutex};
  return std::make_shared<PyEngine>(PyEngine{std::move(slot)});
}

}  // namespace becca_bindings
