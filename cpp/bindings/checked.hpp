// checked(): initialised() (common.hpp) for every method of a class held by value, in a header of
// its own so that only the binding files that use it depend on it.
#pragma once

#include <pybind11/pybind11.h>

#include <type_traits>
#include <utility>

#include "common.hpp"

namespace becca_bindings {

// initialised() for every method of a class held by value: checked(what, f) adapts a member
// function, or a callable whose first parameter is the object, to one taking `self` as a handle
// and checking it first, so a method of an object made with __new__ alone raises TypeError
// naming `what` (a string literal: the class's Python name) instead of reading garbage.
template <class C, class R, class... A>
auto checked(const char* what, R (C::*f)(A...) const) {
  return [f, what](py::handle self, A... args) -> R {
    return (initialised<C>(self, what).*f)(std::forward<A>(args)...);
  };
}
template <class C, class R, class... A>
auto checked(const char* what, R (C::*f)(A...)) {
  return [f, what](py::handle self, A... args) -> R {
    return (initialised<C>(self, what).*f)(std::forward<A>(args)...);
  };
}
template <class F, class L, class R, class S, class... A>
auto checked_callable(const char* what, F f, R (L::*)(S, A...) const) {
  using C = std::remove_cv_t<std::remove_reference_t<S>>;
  return [f, what](py::handle self, A... args) -> R { return f(initialised<C>(self, what), std::forward<A>(args)...); };
}
template <class F>
auto checked(const char* what, F f) {
  return checked_callable(what, f, &F::operator());
}

}  // namespace becca_bindings
