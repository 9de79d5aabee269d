// What every binding file shares: the lock that never waits with the GIL held, the guards
// against objects made with __new__ alone, and the one dispatch over the state widths.
#pragma once

#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <variant>

#include "becca/core/width.hpp"

namespace becca_bindings {

namespace py = pybind11;

// --- Locks ---------------------------------------------------------------------------------

// Takes `mutex` for a caller that holds the GIL: at once when it is free, else with the GIL
// released while waiting, so a thread waiting for a busy object (one that another thread is
// using with the GIL released) never stalls the other Python threads, and the two locks
// cannot deadlock. Code that has released the GIL already takes the mutex with a plain
// std::lock_guard.
class Locked {
 public:
  explicit Locked(std::mutex& mutex) : lock_(mutex, std::try_to_lock) {
    if (!lock_.owns_lock()) {
      py::gil_scoped_release release;
      lock_.lock();
    }
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

// An object and the mutex that guards it, owned together.
template <class T>
struct Guarded {
  std::mutex mutex;
  T value;
  template <class... A>
  explicit Guarded(A&&... args) : value(std::forward<A>(args)...) {}
};

// --- Objects made with __new__ alone ---------------------------------------------------------

// The C++ object of `self`, an instance of a bound class T held by value (the default
// holder). An instance made by T.__new__(T) without __init__ holds uninitialised memory:
// TypeError naming `what` instead.
template <class T>
T& initialised(py::handle self, const char* what) {
  auto* inst = reinterpret_cast<py::detail::instance*>(self.ptr());
  const py::detail::type_info* type = py::detail::get_type_info(typeid(T));
  if (!type || !py::isinstance(self, py::handle(reinterpret_cast<PyObject*>(type->type))))
    throw py::type_error(std::string(what) + ": expected a " + what);
  auto vh = inst->get_value_and_holder(type);
  if (!vh.holder_constructed())
    throw py::type_error(std::string(what) + " was never initialised (made with __new__?); create it with bc." + what +
                         "(...)");
  return *static_cast<T*>(vh.value_ptr());
}

// For classes held by std::shared_ptr (the engine's objects): every method takes its object
// as the holder, which pybind11 refuses to make for an object that has none (a cast_error,
// turned into TypeError by the module's exception translator, see kUninitialisedMessage).
// held(f) adapts a member function, or a callable whose first parameter is the object.
template <class C, class R, class... A>
auto held(R (C::*f)(A...) const) {
  return [f](const std::shared_ptr<C>& self, A... args) -> R { return ((*self).*f)(std::forward<A>(args)...); };
}
template <class C, class R, class... A>
auto held(R (C::*f)(A...)) {
  return [f](const std::shared_ptr<C>& self, A... args) -> R { return ((*self).*f)(std::forward<A>(args)...); };
}
template <class F, class L, class R, class S, class... A>
auto held_callable(F f, R (L::*)(S, A...) const) {
  using C = std::remove_cv_t<std::remove_reference_t<S>>;
  return [f](const std::shared_ptr<C>& self, A... args) -> R { return f(*self, std::forward<A>(args)...); };
}
template <class F>
auto held(F f) {
  return held_callable(f, &F::operator());
}
// A read-only data member of a snapshot struct (Plan, Chain, SequenceInfo), read through the holder.
template <class C, class D>
auto held_field(D C::*member) {
  return [member](const std::shared_ptr<C>& self) -> D { return (*self).*member; };
}

inline constexpr const char* kUninitialisedMessage =
    "this object was never initialised (made with __new__ without __init__ or __setstate__)";

// --- State widths --------------------------------------------------------------------------

// The engine's objects are templates over the state width W; which width carries n_bits is
// decided in C++ (becca/core/width.hpp: width_for, at_width, ByWidth). An object is a
// ByWidth<T> (std::variant of T<64>, T<256>, T<1024>), a method is written once as a generic
// lambda given to std::visit, and at_width() builds the right one.
inline constexpr std::size_t kMaxBits = becca::kMaxBits;  // the widest width: bc.MAX_BITS

using becca::at_width;
using becca::ByWidth;
using becca::Width;

// The width W of a T<W> (a state-width template: Goal, SequenceLibrary, the binding's views).
template <class T>
struct width_of;
template <template <std::size_t> class T, std::size_t W>
struct width_of<T<W>> : std::integral_constant<std::size_t, W> {};
template <class T>
inline constexpr std::size_t width_of_v = width_of<std::decay_t<T>>::value;

// n_bits from Python: ValueError (becca::checked_n_bits' std::invalid_argument) unless
// 1..kMaxBits.
inline std::size_t checked_n_bits(std::int64_t n_bits) { return becca::checked_n_bits(n_bits); }

// --- Arguments converted by the binding, with a Python type in the signature -----------------

// An argument pybind11 passes through untouched (any object), converted and checked by the
// binding itself (so its errors stay the binding's ValueError/TypeError), shown in signatures
// and the generated stub as the Python type Name::name.
template <class Name>
struct Annotated {
  py::object obj;
  operator const py::object&() const { return obj; }
  bool is_none() const { return obj.is_none(); }
};

struct SeedName {
  static constexpr auto name = py::detail::const_name("typing.SupportsIndex");
};
struct OptionalSeedName {
  static constexpr auto name = py::detail::const_name("typing.SupportsIndex | None");
};
using SeedArg = Annotated<SeedName>;                  // a seed: an int in [0, 2**64)
using OptionalSeedArg = Annotated<OptionalSeedName>;  // a seed or None

}  // namespace becca_bindings

namespace pybind11::detail {
template <class Name>
struct type_caster<becca_bindings::Annotated<Name>> {
  PYBIND11_TYPE_CASTER(becca_bindings::Annotated<Name>, Name::name);
  bool load(handle src, bool) {
    value.obj = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const becca_bindings::Annotated<Name>& v, return_value_policy, handle) {
    return v.obj.inc_ref();
  }
};
}  // namespace pybind11::detail
