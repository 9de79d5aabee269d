// Python bindings of the S-Learning Engine: Goal, SequenceLibrary, Engine, Plan, Chain,
// SequenceInfo.
//
// Python never sees the state width W. Each Python object holds a type-erased interface
// (AnyLibrary / AnyEngine) implemented by a template for W = 64, 256 or 1024, chosen as the
// smallest width that holds n_bits. Everything a caller passes is validated here; the C++
// core decides, this file only translates.
//
// Threads: calls that can take long over a big library (matching, plans, plan_table, chains,
// save, load, to_bytes) release the GIL. Each library (or engine, which owns its library) has
// one mutex, held for every access, so two Python threads can never touch it at once. No
// thread ever blocks on a mutex while holding the GIL (GilLock releases it to wait), so the
// two locks cannot deadlock and a busy object never stalls the other Python threads.
//
// Objects made with __new__ alone (pickle does that) have no C++ part: every method takes its
// object as the holder (held()), which pybind11 refuses to make for them: TypeError, no crash.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "becca/core/chain_search.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/goal.hpp"
#include "becca/core/persistence.hpp"
#include "becca/core/sequence_library.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;
using becca_bindings::to_bitset;
using becca_bindings::to_numpy;

namespace {

constexpr std::int64_t kMaxBits = 1024;

// --- Locks ---------------------------------------------------------------------------------

// Locks an object's mutex for a caller that holds the GIL: at once when it is free, else with
// the GIL released while waiting, so a thread waiting for a busy object (one that another
// thread is saving or querying with the GIL released) never stalls the other Python threads.
// (Code that has released the GIL already takes the mutex with a plain std::lock_guard.)
class GilLock {
 public:
  explicit GilLock(std::mutex& mutex) : lock_(mutex, std::try_to_lock) {
    if (!lock_.owns_lock()) {
      py::gil_scoped_release release;
      lock_.lock();
    }
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

// --- Uninitialised objects ------------------------------------------------------------------

// `Class.__new__(Class)` makes a Python object whose C++ part was never built (pickle does
// that before __setstate__). pybind11 hands such an object to a method taking `T&` or `T*`
// as freshly allocated, unconstructed memory, so every method of the bound classes takes its
// object as the holder (std::shared_ptr<T>) instead: pybind11 refuses to make a holder from
// an object that has none (a cast_error, turned into TypeError in bind_engine).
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

constexpr const char* kUninitialisedMessage =
    "this object was never initialised (made with __new__ without __init__ or __setstate__)";

// --- Argument checks ---------------------------------------------------------------------

std::size_t checked_n_bits(std::int64_t n_bits) {
  if (n_bits < 1 || n_bits > kMaxBits)
    throw py::value_error("n_bits must be between 1 and " + std::to_string(kMaxBits) + ", got " +
                          std::to_string(n_bits));
  return static_cast<std::size_t>(n_bits);
}

std::size_t width_for(std::size_t n_bits) { return n_bits <= 64 ? 64 : n_bits <= 256 ? 256 : 1024; }

becca::LearningParams make_params(std::int64_t max_length, double initial_weight, double reinforce_amount,
                                  double weaken_factor, double drop_threshold, std::int64_t capacity) {
  if (max_length < 2 || max_length > static_cast<std::int64_t>(becca::kMaxSequenceLength))
    throw py::value_error("max_length must be between 2 and " + std::to_string(becca::kMaxSequenceLength) + ", got " +
                          std::to_string(max_length));
  if (capacity < 0) throw py::value_error("capacity must be >= 0 (0 = unlimited), got " + std::to_string(capacity));
  becca::LearningParams p;
  p.max_length = static_cast<std::size_t>(max_length);
  p.initial_weight = initial_weight;
  p.reinforce_amount = reinforce_amount;
  p.weaken_factor = weaken_factor;
  p.drop_threshold = drop_threshold;
  p.capacity = static_cast<std::size_t>(capacity);
  p.validate();  // std::invalid_argument -> ValueError naming the parameter
  return p;
}

becca::RecordingParams make_recording(bool record, std::int64_t recurrence_threshold, std::int64_t candidate_capacity,
                                      std::int64_t forget_after, std::int64_t max_window) {
  if (recurrence_threshold < 1)
    throw py::value_error("recurrence_threshold must be >= 1, got " + std::to_string(recurrence_threshold));
  if (candidate_capacity < 1)
    throw py::value_error("candidate_capacity must be >= 1, got " + std::to_string(candidate_capacity));
  if (forget_after < 0) throw py::value_error("forget_after must be >= 0 (0 = never), got " + std::to_string(forget_after));
  if (max_window < 0 || max_window == 1 || max_window > 16)
    throw py::value_error("max_window must be 0 (= max_length) or 2..16, got " + std::to_string(max_window));
  becca::RecordingParams r;
  r.enabled = record;
  r.recurrence_threshold = static_cast<std::size_t>(recurrence_threshold);
  r.candidate_capacity = static_cast<std::size_t>(candidate_capacity);
  r.forget_after = static_cast<std::uint64_t>(forget_after);
  r.max_window = static_cast<std::size_t>(max_window);
  return r;
}

py::dict recording_dict(const becca::RecordingParams& r) {
  py::dict d;
  d["record"] = r.enabled;
  d["recurrence_threshold"] = r.recurrence_threshold;
  d["candidate_capacity"] = r.candidate_capacity;
  d["forget_after"] = r.forget_after;
  d["max_window"] = r.max_window;
  return d;
}

becca::ChainLimits make_limits(std::int64_t max_hops, std::int64_t node_budget, std::int64_t max_chains) {
  if (max_hops < 1) throw py::value_error("max_hops must be >= 1, got " + std::to_string(max_hops));
  if (node_budget < 1) throw py::value_error("node_budget must be >= 1, got " + std::to_string(node_budget));
  if (max_chains < 1) throw py::value_error("max_chains must be >= 1, got " + std::to_string(max_chains));
  becca::ChainLimits l;
  l.max_hops = static_cast<std::size_t>(max_hops);
  l.node_budget = static_cast<std::size_t>(node_budget);
  l.max_chains = static_cast<std::size_t>(max_chains);
  return l;
}

py::dict params_dict(const becca::LearningParams& p) {
  py::dict d;
  d["max_length"] = p.max_length;
  d["initial_weight"] = p.initial_weight;
  d["reinforce_amount"] = p.reinforce_amount;
  d["weaken_factor"] = p.weaken_factor;
  d["drop_threshold"] = p.drop_threshold;
  d["capacity"] = p.capacity;
  return d;
}

std::uint64_t checked_id(std::int64_t id) {
  if (id < 0) throw py::key_error("no sequence with id " + std::to_string(id) + " (ids are >= 0)");
  return static_cast<std::uint64_t>(id);
}

// Runs `f`, turning the core's "unknown id" (std::out_of_range) into KeyError.
template <class F>
auto with_key_error(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::out_of_range& e) {
    throw py::key_error(e.what());
  }
}

// A path argument (str, bytes or os.PathLike) as a string; ValueError for an empty one or one
// with a NUL byte (becca::detail::check_path), before anything touches the file system.
std::string fspath(const py::object& path) {
  const std::string text = py::module_::import("os").attr("fspath")(path).cast<std::string>();
  becca::detail::check_path(text);  // std::invalid_argument -> ValueError
  return text;
}

void check_loadable(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    PyErr_SetString(PyExc_FileNotFoundError, ("no such file: '" + path + "'").c_str());
    throw py::error_already_set();
  }
  if (std::filesystem::is_directory(path, error)) {
    PyErr_SetString(PyExc_IsADirectoryError, ("'" + path + "' is a directory, not a library or engine file").c_str());
    throw py::error_already_set();
  }
}

becca::FileHeader header_of(const std::string& path) {
  check_loadable(path);
  becca::FileHeader header;
  {
    py::gil_scoped_release release;
    header = becca::read_file_header(path);
  }
  return header;
}

template <std::size_t W>
py::array_t<bool> states_to_numpy(const std::vector<becca::State<W>>& states, std::size_t n_bits) {
  py::array_t<bool> out({static_cast<py::ssize_t>(states.size()), static_cast<py::ssize_t>(n_bits)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < states.size(); ++i)
    for (std::size_t b = 0; b < n_bits; ++b) w(i, b) = states[i][b];
  return out;
}

py::array_t<std::int64_t> ids_to_numpy(const std::vector<std::uint64_t>& ids) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(ids.size()));
  auto w = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < ids.size(); ++i) w(i) = static_cast<std::int64_t>(ids[i]);
  return out;
}

// Checks the number of states of a sequence before any of them is converted (a huge array
// must not cost its conversion before the length error).
void check_sequence_length(std::size_t count, std::size_t max_length) {
  if (count < 2 || count > max_length)
    throw py::value_error("a sequence needs 2 to " + std::to_string(max_length) + " states (max_length), got " +
                          std::to_string(count));
}

// A sequence of 2..max_length states from Python: a 2-D array (n_states, n_bits) or a
// list/tuple of 1-D arrays. Shape and length are checked before anything is converted.
template <std::size_t W>
std::vector<becca::State<W>> states_from_python(const py::handle& obj, std::size_t n_bits, std::size_t max_length) {
  std::vector<becca::State<W>> states;
  if (py::isinstance<py::array>(obj)) {
    auto arr = py::reinterpret_borrow<py::array>(obj);
    if (arr.ndim() != 2)
      throw py::value_error("states: expected a 2-D array (n_states, " + std::to_string(n_bits) + ") or a list of " +
                            "1-D arrays, got a " + std::to_string(arr.ndim()) + "-D array");
    check_sequence_length(static_cast<std::size_t>(arr.shape(0)), max_length);
    if (static_cast<std::size_t>(arr.shape(1)) != n_bits)
      throw py::value_error("states: expected a 2-D array (n_states, " + std::to_string(n_bits) + "), got shape (" +
                            std::to_string(arr.shape(0)) + ", " + std::to_string(arr.shape(1)) + ")");
    for (py::ssize_t i = 0; i < arr.shape(0); ++i) {
      const std::string what = "states[" + std::to_string(i) + "]";
      states.push_back(to_bitset<W>(arr[py::int_(i)], n_bits, what.c_str()));
    }
    return states;
  }
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj))
    throw py::value_error("states: expected a list of 1-D arrays of length " + std::to_string(n_bits) +
                          " or a 2-D array (n_states, " + std::to_string(n_bits) + "), got " +
                          py::str(py::type::handle_of(obj)).cast<std::string>());
  auto seq = py::reinterpret_borrow<py::sequence>(obj);
  check_sequence_length(seq.size(), max_length);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string what = "states[" + std::to_string(i) + "]";
    states.push_back(to_bitset<W>(seq[i], n_bits, what.c_str()));
  }
  return states;
}

// --- Goal ----------------------------------------------------------------------------------

template <class G>
struct goal_width;
template <std::size_t W>
struct goal_width<becca::Goal<W>> {
  static constexpr std::size_t value = W;
};

// A goal of n_bits-bit masks, held at the width that carries n_bits.
class PyGoal {
 public:
  explicit PyGoal(const py::object& masks) {
    py::array arr;
    try {
      arr = py::module_::import("numpy").attr("asarray")(masks);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
      throw py::value_error(std::string("goal masks must be arrays of one common length: ") + e.what());
    }
    if (arr.size() == 0) throw py::value_error("a goal needs at least one mask with at least one bit set");
    if (arr.ndim() == 1) arr = arr.attr("reshape")(1, -1);
    if (arr.ndim() != 2)
      throw py::value_error("goal: expected a list of 1-D masks or a 2-D array (n_masks, n_bits), got a " +
                            std::to_string(arr.ndim()) + "-D array");
    n_bits_ = static_cast<std::size_t>(arr.shape(1));
    if (n_bits_ > static_cast<std::size_t>(kMaxBits))
      throw py::value_error("goal masks have " + std::to_string(n_bits_) + " bits; n_bits must be between 1 and " +
                            std::to_string(kMaxBits));
    switch (width_for(n_bits_)) {
      case 64: goal_ = build<64>(arr); break;
      case 256: goal_ = build<256>(arr); break;
      default: goal_ = build<1024>(arr); break;
    }
  }

  std::size_t n_bits() const { return n_bits_; }
  std::size_t n_masks() const {
    return std::visit([](const auto& g) { return g.size(); }, goal_);
  }

  template <std::size_t W>
  const becca::Goal<W>& get(std::size_t expected_n_bits) const {
    if (n_bits_ != expected_n_bits)
      throw py::value_error("goal has " + std::to_string(n_bits_) + "-bit masks but states have " +
                            std::to_string(expected_n_bits) + " bits");
    return std::get<becca::Goal<W>>(goal_);
  }

  bool satisfied(const py::handle& state) const {
    return std::visit(
        [&](const auto& g) {
          constexpr std::size_t W = goal_width<std::decay_t<decltype(g)>>::value;
          return g.satisfied(to_bitset<W>(state, n_bits_, "state"));
        },
        goal_);
  }

  py::array_t<bool> masks() const {
    return std::visit(
        [&](const auto& g) {
          constexpr std::size_t W = goal_width<std::decay_t<decltype(g)>>::value;
          return states_to_numpy<W>(g.masks(), n_bits_);
        },
        goal_);
  }

 private:
  template <std::size_t W>
  static becca::Goal<W> build(const py::array& arr) {
    const std::size_t n_bits = static_cast<std::size_t>(arr.shape(1));
    std::vector<becca::State<W>> masks;
    for (py::ssize_t i = 0; i < arr.shape(0); ++i) {
      const std::string what = "goal mask " + std::to_string(i);
      masks.push_back(to_bitset<W>(arr[py::int_(i)], n_bits, what.c_str()));
    }
    return becca::Goal<W>(std::move(masks));  // std::invalid_argument (all-zero mask) -> ValueError
  }

  std::size_t n_bits_ = 0;
  std::variant<becca::Goal<64>, becca::Goal<256>, becca::Goal<1024>> goal_{becca::Goal<64>(becca::State<64>(1))};
};

// Goal argument: a Goal, or anything Goal() accepts.
std::shared_ptr<PyGoal> as_goal(const py::handle& obj) {
  if (py::isinstance<PyGoal>(obj)) return obj.cast<std::shared_ptr<PyGoal>>();
  return std::make_shared<PyGoal>(py::reinterpret_borrow<py::object>(obj));
}

// --- Plans ---------------------------------------------------------------------------------

struct PyPlan {
  std::int64_t id;
  std::int64_t steps_to_goal;
  bool reaches_goal;
  double weight;
  std::int64_t length;
  std::int64_t uses, successes, failures;
  py::array_t<bool> next_state;
};

template <std::size_t W>
py::list plans_to_python(const std::vector<becca::Plan<W>>& plans, std::size_t n_bits) {
  py::list out;
  for (const auto& p : plans) {
    out.append(PyPlan{static_cast<std::int64_t>(p.id), static_cast<std::int64_t>(p.steps_to_goal), p.reaches_goal,
                      p.weight, static_cast<std::int64_t>(p.length), static_cast<std::int64_t>(p.uses),
                      static_cast<std::int64_t>(p.successes), static_cast<std::int64_t>(p.failures),
                      to_numpy<W>(p.next_state, n_bits)});
  }
  return out;
}

template <std::size_t W>
py::dict plans_to_table(const std::vector<becca::Plan<W>>& plans) {
  const auto n = static_cast<py::ssize_t>(plans.size());
  py::array_t<std::int64_t> id(n), steps(n), length(n), uses(n), successes(n), failures(n);
  py::array_t<bool> reaches(n);
  py::array_t<double> weight(n);
  auto wid = id.mutable_unchecked<1>(), wsteps = steps.mutable_unchecked<1>(), wlen = length.mutable_unchecked<1>(),
       wuses = uses.mutable_unchecked<1>(), wsucc = successes.mutable_unchecked<1>(),
       wfail = failures.mutable_unchecked<1>();
  auto wreach = reaches.mutable_unchecked<1>();
  auto wweight = weight.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& p = plans[static_cast<std::size_t>(i)];
    wid(i) = static_cast<std::int64_t>(p.id);
    wsteps(i) = static_cast<std::int64_t>(p.steps_to_goal);
    wreach(i) = p.reaches_goal;
    wweight(i) = p.weight;
    wlen(i) = static_cast<std::int64_t>(p.length);
    wuses(i) = static_cast<std::int64_t>(p.uses);
    wsucc(i) = static_cast<std::int64_t>(p.successes);
    wfail(i) = static_cast<std::int64_t>(p.failures);
  }
  py::dict d;
  d["id"] = id;
  d["steps_to_goal"] = steps;
  d["reaches_goal"] = reaches;
  d["weight"] = weight;
  d["length"] = length;
  d["uses"] = uses;
  d["successes"] = successes;
  d["failures"] = failures;
  return d;
}

// --- Chains --------------------------------------------------------------------------------

struct PyChain {
  std::vector<std::int64_t> ids;
  std::vector<std::int64_t> hop_steps;
  std::int64_t steps_to_goal;
  double reliability;
  py::array_t<bool> junctions;  // (hops - 1, n_bits)
  py::array_t<bool> next_state;
};

template <std::size_t W>
py::list chains_to_python(const std::vector<becca::Chain<W>>& chains, std::size_t n_bits) {
  py::list out;
  for (const auto& c : chains) {
    PyChain p;
    p.ids.assign(c.ids.begin(), c.ids.end());
    p.hop_steps.assign(c.hop_steps.begin(), c.hop_steps.end());
    p.steps_to_goal = static_cast<std::int64_t>(c.steps_to_goal);
    p.reliability = c.reliability;
    p.junctions = states_to_numpy<W>(c.junctions, n_bits);
    p.next_state = to_numpy<W>(c.next_state, n_bits);
    out.append(std::move(p));
  }
  return out;
}

// --- Library -------------------------------------------------------------------------------

class AnyLibrary {
 public:
  virtual ~AnyLibrary() = default;
  virtual std::size_t n_bits() const = 0;
  virtual becca::LearningParams params() const = 0;
  virtual std::size_t size() const = 0;
  virtual bool contains(std::uint64_t id) const = 0;
  virtual std::uint64_t add(const py::handle& states) = 0;
  virtual py::array_t<std::int64_t> ids() const = 0;
  virtual py::array_t<bool> sequence(std::uint64_t id) const = 0;
  virtual becca::SequenceInfo info(std::uint64_t id) const = 0;
  virtual py::array_t<std::int64_t> matching(const py::handle& state) const = 0;
  virtual py::list plans(const py::handle& state, const PyGoal& goal, bool include_failures) const = 0;
  virtual py::dict plan_table(const py::handle& state, const PyGoal& goal, bool include_failures) const = 0;
  virtual py::list chains(const py::handle& state, const PyGoal& goal, const becca::ChainLimits& limits) const = 0;
  virtual void reinforce(std::uint64_t id) = 0;
  virtual bool weaken(std::uint64_t id) = 0;
  virtual void remove(std::uint64_t id) = 0;
  virtual void clear() = 0;
  virtual void save(const std::string& path) const = 0;
  virtual std::vector<std::uint8_t> serialize() const = 0;  // a library file's bytes
};

// An object (a library or an engine) and the mutex that guards it, owned together.
template <class T>
struct Guarded {
  std::mutex mutex;
  T value;
  explicit Guarded(T v) : value(std::move(v)) {}
};

// A view of a library owned by `owner_` (a Guarded library or engine), sharing its mutex.
template <std::size_t W>
class LibraryImpl final : public AnyLibrary {
 public:
  LibraryImpl(std::shared_ptr<void> owner, becca::SequenceLibrary<W>* lib, std::mutex* mutex)
      : owner_(std::move(owner)), lib_(lib), mutex_(mutex) {}

  std::size_t n_bits() const override { return lib_->n_bits(); }
  becca::LearningParams params() const override { return lib_->params(); }
  std::size_t size() const override {
    GilLock lock(*mutex_);
    return lib_->size();
  }
  bool contains(std::uint64_t id) const override {
    GilLock lock(*mutex_);
    return lib_->contains(id);
  }
  std::uint64_t add(const py::handle& obj) override {
    const auto states = states_from_python<W>(obj, n_bits(), lib_->max_length());
    GilLock lock(*mutex_);
    return lib_->add(states);
  }
  py::array_t<std::int64_t> ids() const override {
    std::vector<std::uint64_t> ids;
    {
      GilLock lock(*mutex_);
      ids = lib_->ids();
    }
    return ids_to_numpy(ids);
  }
  py::array_t<bool> sequence(std::uint64_t id) const override {
    std::vector<becca::State<W>> states;
    {
      GilLock lock(*mutex_);
      states = with_key_error([&] { return lib_->sequence(id); });
    }
    return states_to_numpy<W>(states, n_bits());
  }
  becca::SequenceInfo info(std::uint64_t id) const override {
    GilLock lock(*mutex_);
    return with_key_error([&] { return lib_->info(id); });
  }
  py::array_t<std::int64_t> matching(const py::handle& state) const override {
    const auto s = to_bitset<W>(state, n_bits(), "state");
    std::vector<std::uint64_t> ids;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(*mutex_);
      ids = lib_->matching(s);
    }
    return ids_to_numpy(ids);
  }
  py::list plans(const py::handle& state, const PyGoal& goal, bool include_failures) const override {
    return plans_to_python<W>(compute_plans(state, goal, include_failures), n_bits());
  }
  py::dict plan_table(const py::handle& state, const PyGoal& goal, bool include_failures) const override {
    return plans_to_table<W>(compute_plans(state, goal, include_failures));
  }
  py::list chains(const py::handle& state, const PyGoal& goal, const becca::ChainLimits& limits) const override {
    const auto& g = goal.get<W>(n_bits());
    const auto s = to_bitset<W>(state, n_bits(), "state");
    std::vector<becca::Chain<W>> chains;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(*mutex_);
      chains = lib_->chains(s, g, limits);
    }
    return chains_to_python<W>(chains, n_bits());
  }
  void reinforce(std::uint64_t id) override {
    GilLock lock(*mutex_);
    with_key_error([&] { lib_->reinforce(id); });
  }
  bool weaken(std::uint64_t id) override {
    GilLock lock(*mutex_);
    return with_key_error([&] { return lib_->weaken(id); });
  }
  void remove(std::uint64_t id) override {
    GilLock lock(*mutex_);
    with_key_error([&] { lib_->remove(id); });
  }
  void clear() override {
    GilLock lock(*mutex_);
    lib_->clear();
  }
  void save(const std::string& path) const override {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(*mutex_);
    becca::save(*lib_, path);
  }
  std::vector<std::uint8_t> serialize() const override {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(*mutex_);
    return becca::serialize(*lib_);
  }

 private:
  std::vector<becca::Plan<W>> compute_plans(const py::handle& state, const PyGoal& goal, bool include_failures) const {
    const auto& g = goal.get<W>(n_bits());
    const auto s = to_bitset<W>(state, n_bits(), "state");
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(*mutex_);
    return lib_->plans(s, g, include_failures);
  }

  std::shared_ptr<void> owner_;  // keeps the library (and the mutex) alive
  becca::SequenceLibrary<W>* lib_;
  std::mutex* mutex_;
};

template <std::size_t W>
std::shared_ptr<AnyLibrary> wrap_library(becca::SequenceLibrary<W> lib) {
  auto owner = std::make_shared<Guarded<becca::SequenceLibrary<W>>>(std::move(lib));
  auto* library = &owner->value;
  auto* mutex = &owner->mutex;
  return std::make_shared<LibraryImpl<W>>(std::move(owner), library, mutex);
}

std::shared_ptr<AnyLibrary> make_library(std::size_t n_bits, const becca::LearningParams& p) {
  switch (width_for(n_bits)) {
    case 64: return wrap_library<64>(becca::SequenceLibrary<64>(p, n_bits));
    case 256: return wrap_library<256>(becca::SequenceLibrary<256>(p, n_bits));
    default: return wrap_library<1024>(becca::SequenceLibrary<1024>(p, n_bits));
  }
}

template <std::size_t W>
std::shared_ptr<AnyLibrary> load_library_at(const std::string& path) {
  py::gil_scoped_release release;
  return wrap_library<W>(becca::load_library<W>(path));
}

std::shared_ptr<AnyLibrary> load_library(const py::object& path_obj) {
  const std::string path = fspath(path_obj);
  const becca::FileHeader header = header_of(path);
  if (header.kind != becca::FileKind::library)
    throw becca::FormatError("'" + path + "' is an engine file; load it with Engine.load");
  // The width that carries n_bits (the one a new library of n_bits gets), whatever width the
  // file was written at, so goals made for n_bits fit it.
  if (header.n_bits < 1 || header.n_bits > kMaxBits)
    throw becca::FormatError("n_bits in the file is " + std::to_string(header.n_bits) + ", must be between 1 and " +
                             std::to_string(kMaxBits));
  switch (width_for(header.n_bits)) {
    case 64: return load_library_at<64>(path);
    case 256: return load_library_at<256>(path);
    default: return load_library_at<1024>(path);
  }
}

// --- Engine --------------------------------------------------------------------------------

class AnyEngine {
 public:
  virtual ~AnyEngine() = default;
  virtual std::size_t n_bits() const = 0;
  virtual becca::LearningParams params() const = 0;
  virtual std::string observe(const py::handle& state, const py::handle& goal) = 0;
  virtual py::list plans(const PyGoal& goal, bool include_failures) const = 0;
  virtual py::dict plan_table(const PyGoal& goal, bool include_failures) const = 0;
  virtual py::list chains(const PyGoal& goal, const becca::ChainLimits& limits) const = 0;
  virtual becca::RecordingParams recording() const = 0;
  virtual std::uint64_t recorded() const = 0;
  virtual std::size_t candidate_count() const = 0;
  virtual void set_recording_view(const py::handle& first, const py::handle& rest) = 0;
  virtual py::object recording_view() const = 0;
  virtual void follow(std::uint64_t id, std::int64_t steps_to_goal) = 0;
  virtual void cancel() = 0;
  virtual py::object following() const = 0;
  virtual std::size_t steps_followed() const = 0;
  virtual py::array_t<bool> history() const = 0;
  virtual void reset_history() = 0;
  virtual std::shared_ptr<AnyLibrary> library() = 0;
  virtual void save(const std::string& path) const = 0;
  virtual std::vector<std::uint8_t> serialize() const = 0;  // an engine file's bytes
};

template <std::size_t W>
class EngineImpl final : public AnyEngine {
 public:
  explicit EngineImpl(becca::Engine<W> engine) : shared_(std::make_shared<Guarded<becca::Engine<W>>>(std::move(engine))) {}

  std::size_t n_bits() const override { return engine().n_bits(); }
  becca::LearningParams params() const override { return engine().params(); }

  std::string observe(const py::handle& state, const py::handle& goal_obj) override {
    // Convert and check everything before touching the engine, so a bad argument changes nothing.
    std::shared_ptr<PyGoal> goal;
    if (!goal_obj.is_none()) goal = as_goal(goal_obj);
    const becca::Goal<W>* g = goal ? &goal->get<W>(n_bits()) : nullptr;
    const auto s = to_bitset<W>(state, n_bits(), "state");
    GilLock lock(shared_->mutex);
    const becca::Event event = g ? engine().observe(s, *g) : engine().observe(s);
    return becca::event_name(event);
  }
  py::list plans(const PyGoal& goal, bool include_failures) const override {
    return plans_to_python<W>(compute_plans(goal, include_failures), n_bits());
  }
  py::dict plan_table(const PyGoal& goal, bool include_failures) const override {
    return plans_to_table<W>(compute_plans(goal, include_failures));
  }
  py::list chains(const PyGoal& goal, const becca::ChainLimits& limits) const override {
    const auto& g = goal.get<W>(n_bits());
    std::vector<becca::Chain<W>> chains;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(shared_->mutex);
      chains = engine().chains(g, limits);  // std::logic_error before any observe -> RuntimeError
    }
    return chains_to_python<W>(chains, n_bits());
  }
  becca::RecordingParams recording() const override { return engine().recording_params(); }
  std::uint64_t recorded() const override {
    GilLock lock(shared_->mutex);
    return engine().recorded();
  }
  std::size_t candidate_count() const override {
    GilLock lock(shared_->mutex);
    return engine().recorder().candidate_count();
  }
  void set_recording_view(const py::handle& first, const py::handle& rest) override {
    const auto r = to_bitset<W>(rest, n_bits(), "record_view");
    const auto f = first.is(rest) ? r : to_bitset<W>(first, n_bits(), "record_first_view");
    if (f.none()) throw py::value_error("record_first_view: no bit set (no window could be recorded)");
    GilLock lock(shared_->mutex);
    engine().set_recording_view(f, r);
  }
  py::object recording_view() const override {
    GilLock lock(shared_->mutex);
    const becca::RecordingView<W>* view = engine().recording_view();
    if (view == nullptr) return py::none();
    py::dict d;
    d["first"] = to_numpy<W>(view->first, n_bits());
    d["rest"] = to_numpy<W>(view->rest, n_bits());
    return d;
  }
  void follow(std::uint64_t id, std::int64_t steps_to_goal) override {
    if (steps_to_goal < 1)
      throw py::value_error("steps_to_goal must be >= 1 (the index of the goal element), got " +
                            std::to_string(steps_to_goal));
    GilLock lock(shared_->mutex);
    with_key_error([&] { engine().follow(id, static_cast<std::size_t>(steps_to_goal)); });
  }
  void cancel() override {
    GilLock lock(shared_->mutex);
    engine().cancel();
  }
  py::object following() const override {
    GilLock lock(shared_->mutex);
    const auto id = engine().following();
    if (!id) return py::none();
    return py::int_(*id);
  }
  std::size_t steps_followed() const override {
    GilLock lock(shared_->mutex);
    return engine().steps_followed();
  }
  py::array_t<bool> history() const override {
    std::vector<becca::State<W>> states;
    {
      GilLock lock(shared_->mutex);
      states.assign(engine().history().begin(), engine().history().end());
    }
    return states_to_numpy<W>(states, n_bits());
  }
  void reset_history() override {
    GilLock lock(shared_->mutex);
    engine().reset_history();
  }
  std::shared_ptr<AnyLibrary> library() override {
    return std::make_shared<LibraryImpl<W>>(shared_, &shared_->value.library(), &shared_->mutex);
  }
  void save(const std::string& path) const override {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(shared_->mutex);
    becca::save(engine(), path);
  }
  std::vector<std::uint8_t> serialize() const override {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(shared_->mutex);
    return becca::serialize(engine());
  }

 private:
  becca::Engine<W>& engine() { return shared_->value; }
  const becca::Engine<W>& engine() const { return shared_->value; }

  std::vector<becca::Plan<W>> compute_plans(const PyGoal& goal, bool include_failures) const {
    const auto& g = goal.get<W>(n_bits());
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(shared_->mutex);
    return engine().plans(g, include_failures);  // std::logic_error before any observe -> RuntimeError
  }

  std::shared_ptr<Guarded<becca::Engine<W>>> shared_;  // shared with the library views it hands out
};

std::shared_ptr<AnyEngine> make_engine(std::size_t n_bits, const becca::LearningParams& p,
                                       const becca::RecordingParams& r) {
  switch (width_for(n_bits)) {
    case 64: return std::make_shared<EngineImpl<64>>(becca::Engine<64>(p, n_bits, r));
    case 256: return std::make_shared<EngineImpl<256>>(becca::Engine<256>(p, n_bits, r));
    default: return std::make_shared<EngineImpl<1024>>(becca::Engine<1024>(p, n_bits, r));
  }
}

template <std::size_t W>
std::shared_ptr<AnyEngine> load_engine_at(const std::string& path) {
  py::gil_scoped_release release;
  return std::make_shared<EngineImpl<W>>(becca::load_engine<W>(path));
}

std::shared_ptr<AnyEngine> engine_from_bytes(const py::bytes& data_obj);  // below

// The engine inside an agent file (docs/file-formats.md, "Agent file"; written by Agent.save),
// or null if `path` is not one. The container's lengths are checked against the file's size
// before the engine (checksummed on its own) is read.
std::shared_ptr<AnyEngine> engine_of_agent_file(const std::string& path) {
  becca::detail::InputFile file;
  becca::detail::open_input(path, file);
  std::uint8_t head[28] = {};
  file.stream.read(reinterpret_cast<char*>(head), sizeof head);
  if (file.stream.gcount() < 8 || std::memcmp(head, "BECCAAGT", 8) != 0) return nullptr;
  if (file.stream.gcount() != sizeof head) throw becca::FormatError("agent file truncated: no room for its header");
  auto u64_at = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(head[at + i]) << (8 * i);
    return v;
  };
  const std::uint32_t version = static_cast<std::uint32_t>(u64_at(8) & 0xFFFFFFFFu);
  if (version != 1) throw becca::FormatError("unsupported agent file version " + std::to_string(version));
  const std::uint64_t json_length = u64_at(12), engine_length = u64_at(20);
  if (json_length > file.size || engine_length > file.size || 28 + json_length + engine_length + 4 != file.size)
    throw becca::FormatError("agent file: its header does not match its size (truncated or damaged)");
  std::string engine(static_cast<std::size_t>(engine_length), '\0');
  file.stream.seekg(static_cast<std::streamoff>(28 + json_length));
  file.stream.read(&engine[0], static_cast<std::streamsize>(engine_length));
  if (static_cast<std::uint64_t>(file.stream.gcount()) != engine_length)
    throw becca::IoError("error while reading '" + path + "'");
  return engine_from_bytes(py::bytes(engine));
}

std::shared_ptr<AnyEngine> load_engine(const py::object& path_obj) {
  const std::string path = fspath(path_obj);
  check_loadable(path);
  if (auto engine = engine_of_agent_file(path)) return engine;
  const becca::FileHeader header = header_of(path);
  if (header.kind != becca::FileKind::engine)
    throw becca::FormatError("'" + path + "' is a library file; load it with SequenceLibrary.load");
  if (header.n_bits < 1 || header.n_bits > kMaxBits)
    throw becca::FormatError("n_bits in the file is " + std::to_string(header.n_bits) + ", must be between 1 and " +
                             std::to_string(kMaxBits));
  switch (width_for(header.n_bits)) {  // see load_library
    case 64: return load_engine_at<64>(path);
    case 256: return load_engine_at<256>(path);
    default: return load_engine_at<1024>(path);
  }
}

// --- In memory (pickle, copy, the agent file) -------------------------------------------------

// The header of serialized bytes, with n_bits checked; `kind` is what the caller expects.
becca::FileHeader header_of_bytes(const std::string& data, becca::FileKind kind) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  const becca::FileHeader header = becca::read_header(bytes, data.size());
  if (header.kind != kind)
    throw becca::FormatError(std::string("these are the bytes of ") +
                             (header.kind == becca::FileKind::engine ? "an engine" : "a library") + ", expected " +
                             (kind == becca::FileKind::engine ? "an engine" : "a library"));
  if (header.n_bits < 1 || header.n_bits > kMaxBits)
    throw becca::FormatError("n_bits in the bytes is " + std::to_string(header.n_bits) + ", must be between 1 and " +
                             std::to_string(kMaxBits));
  return header;
}

std::shared_ptr<AnyLibrary> library_from_bytes(const py::bytes& data_obj) {
  const std::string data = data_obj;
  const becca::FileHeader header = header_of_bytes(data, becca::FileKind::library);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  py::gil_scoped_release release;
  switch (width_for(header.n_bits)) {
    case 64: return wrap_library<64>(becca::deserialize_library<64>(bytes, data.size()));
    case 256: return wrap_library<256>(becca::deserialize_library<256>(bytes, data.size()));
    default: return wrap_library<1024>(becca::deserialize_library<1024>(bytes, data.size()));
  }
}

std::shared_ptr<AnyEngine> engine_from_bytes(const py::bytes& data_obj) {
  const std::string data = data_obj;
  const becca::FileHeader header = header_of_bytes(data, becca::FileKind::engine);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  py::gil_scoped_release release;
  switch (width_for(header.n_bits)) {
    case 64: return std::make_shared<EngineImpl<64>>(becca::deserialize_engine<64>(bytes, data.size()));
    case 256: return std::make_shared<EngineImpl<256>>(becca::deserialize_engine<256>(bytes, data.size()));
    default: return std::make_shared<EngineImpl<1024>>(becca::deserialize_engine<1024>(bytes, data.size()));
  }
}

py::bytes to_pybytes(const std::vector<std::uint8_t>& bytes) {
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// --- repr helpers ----------------------------------------------------------------------------

std::string fmt_double(double v) { return py::repr(py::float_(v)).cast<std::string>(); }

std::string params_repr(const becca::LearningParams& p) {
  std::ostringstream out;
  out << "max_length=" << p.max_length << ", initial_weight=" << fmt_double(p.initial_weight)
      << ", reinforce_amount=" << fmt_double(p.reinforce_amount) << ", weaken_factor=" << fmt_double(p.weaken_factor)
      << ", drop_threshold=" << fmt_double(p.drop_threshold) << ", capacity=" << p.capacity;
  return out.str();
}

const char* kParamsDoc = R"doc(
    n_bits: bits per state, 1..1024.
    max_length: longest stored sequence in states, 2..16 (paper: N = 5).
    initial_weight: weight of a new sequence (> 0).
    reinforce_amount: added to the weight on a success or when an identical sequence is added
        again (>= 0).
    weaken_factor: multiplies the weight on a failed prediction, in (0, 1).
    drop_threshold: a weakened sequence whose weight falls below this is removed
        (>= 0, < initial_weight).
    capacity: most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts
        the lowest-weight one (ties: lowest id).
)doc";

const char* kRecordingDoc = R"doc(
    record: continual recording (off by default): windows of 2..max_length observed states
        that recur are added to the library besides the goal-triggered storage.
    recurrence_threshold: sightings after which a window is added (>= 1; default 2).
    candidate_capacity: most candidate windows tracked (>= 1; default 4096); when full the
        least recently seen is forgotten.
    forget_after: a candidate not seen for more than this many observes is dropped
        (>= 0; 0 = never).
    max_window: longest window recorded, in states (0 = max_length, the default; else 2..16).
    record_view: None (default: windows of whole states) or a bool mask of n_bits: recorded
        windows keep only these bits of each observed state (counted and stored as such).
    record_first_view: mask for a window's first element (default: record_view); it needs
        a bit set. Dropping the command bits there lets a window start after any command.
)doc";

const char* kChainsDoc = R"doc(
    Chains join stored sequences: the first starts from the state (its first element is a
    subset of it), each next one starts from the previous one's last element (a junction,
    i.e. a sub-goal), and the last reaches the goal. Best-first search by (steps_to_goal,
    -reliability); reliability = product of weight / (weight + 1). max_hops: most sequences
    per chain (>= 1); node_budget: most expansions (matching queries, the start included;
    >= 1); max_chains: most chains returned (>= 1). Returns a list of Chain, best first.
    A direct plan is a 1-hop chain.
)doc";

}  // namespace

void bind_engine(py::module_& m) {
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const becca::FormatError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const becca::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const py::cast_error& e) {
      // A method called on an object made with __new__ alone (see held()); other cast errors
      // stay RuntimeError, as pybind11 makes them.
      const std::string what = e.what();
      if (what.rfind("Unable to cast from non-held to held instance", 0) == 0)
        PyErr_SetString(PyExc_TypeError, kUninitialisedMessage);
      else
        PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  m.def(
      "_write_file",
      [](const py::object& path, const py::bytes& data) {
        const std::string target = fspath(path);
        const std::string content = data;
        const std::vector<std::uint8_t> bytes(content.begin(), content.end());
        py::gil_scoped_release release;
        becca::detail::write_atomically(target, bytes);
      },
      py::arg("path"), py::arg("data"),
      "Writes `data` to `path` as SequenceLibrary.save and Engine.save write their files: through\n"
      "a temporary file beside it, flushed to the disk and renamed over it. Refuses (OSError) a\n"
      "target that is not a regular file, and (ValueError) a path with a NUL byte. For the\n"
      "Python layer's own files (the agent file).");

  py::class_<becca::SequenceInfo, std::shared_ptr<becca::SequenceInfo>>(m, "SequenceInfo", "Weight and counters of one stored sequence (a snapshot).")
      .def_property_readonly("id", held_field(&becca::SequenceInfo::id), "The sequence's id.")
      .def_property_readonly("length", held_field(&becca::SequenceInfo::length), "Number of states.")
      .def_property_readonly("weight", held_field(&becca::SequenceInfo::weight), "Current weight.")
      .def_property_readonly("uses", held_field(&becca::SequenceInfo::uses), "Times an engine followed it as a plan.")
      .def_property_readonly("successes", held_field(&becca::SequenceInfo::successes), "Times it was reinforced.")
      .def_property_readonly("failures", held_field(&becca::SequenceInfo::failures), "Times it was weakened.")
      .def("__repr__", held([](const becca::SequenceInfo& i) {
        return "SequenceInfo(id=" + std::to_string(i.id) + ", length=" + std::to_string(i.length) +
               ", weight=" + fmt_double(i.weight) + ", uses=" + std::to_string(i.uses) +
               ", successes=" + std::to_string(i.successes) + ", failures=" + std::to_string(i.failures) + ")";
      }));

  py::class_<PyPlan, std::shared_ptr<PyPlan>>(m, "Plan",
                     "A matching sequence offered as a plan (a snapshot taken by plans()).\n\n"
                     "steps_to_goal is the index (>= 1) of the first element satisfying the goal; for a\n"
                     "sequence that does not reach it (reaches_goal False, include_failures=True) it is\n"
                     "length - 1, the horizon over which the sequence predicts no goal.")
      .def_property_readonly("id", held_field(&PyPlan::id), "Id of the sequence.")
      .def_property_readonly("steps_to_goal", held_field(&PyPlan::steps_to_goal), "States until the goal (see the class doc).")
      .def_property_readonly("reaches_goal", held_field(&PyPlan::reaches_goal), "Whether an element after the first satisfies the goal.")
      .def_property_readonly("weight", held_field(&PyPlan::weight), "Weight of the sequence.")
      .def_property_readonly("length", held_field(&PyPlan::length), "Number of states of the sequence.")
      .def_property_readonly("uses", held_field(&PyPlan::uses), "Times it was followed.")
      .def_property_readonly("successes", held_field(&PyPlan::successes), "Times it was reinforced.")
      .def_property_readonly("failures", held_field(&PyPlan::failures), "Times it was weakened.")
      .def_property_readonly("next_state", held_field(&PyPlan::next_state), "Element 1, the state the sequence predicts next (bool array).")
      .def("__repr__", held([](const PyPlan& p) {
        return "Plan(id=" + std::to_string(p.id) + ", steps_to_goal=" + std::to_string(p.steps_to_goal) +
               ", reaches_goal=" + (p.reaches_goal ? "True" : "False") + ", weight=" + fmt_double(p.weight) +
               ", length=" + std::to_string(p.length) + ", uses=" + std::to_string(p.uses) +
               ", successes=" + std::to_string(p.successes) + ", failures=" + std::to_string(p.failures) + ")";
      }));

  py::class_<PyChain, std::shared_ptr<PyChain>>(m, "Chain",
                      "A chained plan (a snapshot taken by chains()): sequences joined end to start from\n"
                      "the current state to a goal state. junctions are the last elements of every\n"
                      "sequence but the final one: the sub-goals the route passes through.")
      .def_property_readonly("ids", held_field(&PyChain::ids), "Ids of the sequences, in order (list of int).")
      .def_property_readonly("hop_steps", held_field(&PyChain::hop_steps),
                    "Steps each sequence contributes: length - 1, and for the last the index of its goal element.")
      .def_property_readonly("steps_to_goal", held_field(&PyChain::steps_to_goal), "States until the goal: the sum of hop_steps.")
      .def_property_readonly("reliability", held_field(&PyChain::reliability), "Product over the sequences of weight / (weight + 1).")
      .def_property_readonly("junctions", held_field(&PyChain::junctions), "(hops - 1, n_bits) bool array: the sub-goals.")
      .def_property_readonly("next_state", held_field(&PyChain::next_state), "Element 1 of the first sequence (bool array).")
      .def_property_readonly("hops", held([](const PyChain& c) { return c.ids.size(); }), "Number of sequences.")
      .def("__repr__", held([](const PyChain& c) {
        std::string ids;
        for (std::size_t i = 0; i < c.ids.size(); ++i) ids += (i ? ", " : "") + std::to_string(c.ids[i]);
        return "Chain(ids=[" + ids + "], steps_to_goal=" + std::to_string(c.steps_to_goal) +
               ", reliability=" + fmt_double(c.reliability) + ", hops=" + std::to_string(c.ids.size()) + ")";
      }));

  py::class_<PyGoal, std::shared_ptr<PyGoal>>(
      m, "Goal",
      "A goal: one or more masks over the state bits; a state satisfies it when any mask is a\n"
      "subset of the state (every bit of that mask is set).")
      .def(py::init<const py::object&>(), py::arg("masks"),
           "Goal(masks): a list of 1-D 0/1 arrays of one length n_bits (1..1024), a 2-D array\n"
           "(n_masks, n_bits), or a single 1-D mask. Each mask needs at least one bit set.")
      .def_property_readonly("n_bits", held(&PyGoal::n_bits), "Bits per mask.")
      .def_property_readonly("masks", held(&PyGoal::masks), "The masks as a (n_masks, n_bits) bool array (a copy).")
      .def("satisfied", held(&PyGoal::satisfied), py::arg("state"), "Whether any mask is a subset of `state`.")
      .def("__len__", held(&PyGoal::n_masks), "Number of masks.")
      .def(py::pickle(held([](const PyGoal& g) { return g.masks(); }),
                      [](const py::object& masks) { return std::make_shared<PyGoal>(masks); }),
           "Pickles as its masks (so copy.deepcopy and multiprocessing work).")
      .def("__repr__", held([](const PyGoal& g) {
        return "Goal(n_masks=" + std::to_string(g.n_masks()) + ", n_bits=" + std::to_string(g.n_bits()) + ")";
      }));

  py::class_<AnyLibrary, std::shared_ptr<AnyLibrary>>(
      m, "SequenceLibrary",
      "The sequence library of the S-Learning Engine: stored state sequences with weights.\n\n"
      "Sequences have 2..max_length states and get ids 0, 1, ... that are never reused.\n"
      "The rules are in docs/algorithm.md.")
      .def(py::init([](std::int64_t n_bits, std::int64_t max_length, double initial_weight, double reinforce_amount,
                       double weaken_factor, double drop_threshold, std::int64_t capacity) {
             const std::size_t bits = checked_n_bits(n_bits);
             return make_library(bits, make_params(max_length, initial_weight, reinforce_amount, weaken_factor,
                                                   drop_threshold, capacity));
           }),
           py::arg("n_bits"), py::arg("max_length") = 5, py::arg("initial_weight") = 1.0,
           py::arg("reinforce_amount") = 1.0, py::arg("weaken_factor") = 0.5, py::arg("drop_threshold") = 0.2,
           py::arg("capacity") = 0, (std::string("An empty library. Raises ValueError naming a bad parameter.\n") + kParamsDoc).c_str())
      .def_property_readonly("n_bits", held(&AnyLibrary::n_bits), "Bits per state.")
      .def_property_readonly("max_length", held([](const AnyLibrary& l) { return l.params().max_length; }),
                             "Longest sequence accepted, in states.")
      .def_property_readonly("params", held([](const AnyLibrary& l) { return params_dict(l.params()); }),
                             "The learning parameters as a dict (keyword arguments of the constructor).")
      .def("add", held(&AnyLibrary::add), py::arg("states"),
           "Stores a sequence (a list of 1-D 0/1 arrays or a 2-D array, oldest state first) and\n"
           "returns its id. An identical stored sequence is reinforced instead and its id returned.\n"
           "Raises ValueError for a bad state or a length outside 2..max_length.")
      .def("__len__", held(&AnyLibrary::size), "Number of stored sequences.")
      .def("__contains__",
           held([](const AnyLibrary& l, const py::object& id) {
             if (!PyIndex_Check(id.ptr()) || py::isinstance<py::bool_>(id)) return false;
             const auto value = py::reinterpret_steal<py::int_>(PyNumber_Index(id.ptr()));
             if (!value) {
               PyErr_Clear();
               return false;
             }
             if (value < py::int_(0) || value > py::int_(UINT64_MAX)) return false;
             return l.contains(value.cast<std::uint64_t>());
           }),
           py::arg("id"), "Whether a sequence with this id is stored.")
      .def("ids", held(&AnyLibrary::ids), "All ids, ascending (int64 array).")
      .def("sequence", held([](const AnyLibrary& l, std::int64_t id) { return l.sequence(checked_id(id)); }), py::arg("id"),
           "The states of a sequence as a (length, n_bits) bool array (a copy). KeyError if unknown.")
      .def("weight", held([](const AnyLibrary& l, std::int64_t id) { return l.info(checked_id(id)).weight; }),
           py::arg("id"), "The weight of a sequence. KeyError if unknown.")
      .def("info", held([](const AnyLibrary& l, std::int64_t id) { return l.info(checked_id(id)); }), py::arg("id"),
           "SequenceInfo (id, length, weight, uses, successes, failures). KeyError if unknown.")
      .def("matching", held(&AnyLibrary::matching), py::arg("state"),
           "Ids (int64 array, ascending) of the sequences whose first element is a subset of `state`.")
      .def("plans",
           held([](const AnyLibrary& l, const py::object& state, const py::object& goal, bool include_failures) {
             return l.plans(state, *as_goal(goal), include_failures);
           }),
           py::arg("state"), py::arg("goal"), py::arg("include_failures") = false,
           "Plans from `state` toward `goal` (a Goal or its masks): the matching sequences with an\n"
           "element after the first that satisfies the goal, as a list of Plan in ascending id order.\n"
           "include_failures=True adds the matching sequences that do not reach the goal.")
      .def("plan_table",
           held([](const AnyLibrary& l, const py::object& state, const py::object& goal, bool include_failures) {
             return l.plan_table(state, *as_goal(goal), include_failures);
           }),
           py::arg("state"), py::arg("goal"), py::arg("include_failures") = true,
           "The plans as a dict of numpy arrays (keys id, steps_to_goal, reaches_goal, weight, length,\n"
           "uses, successes, failures), one entry per plan in ascending id order. Note the default\n"
           "include_failures=True, unlike plans().")
      .def("chains",
           held([](const AnyLibrary& l, const py::object& state, const py::object& goal, std::int64_t max_hops,
              std::int64_t node_budget, std::int64_t max_chains) {
             return l.chains(state, *as_goal(goal), make_limits(max_hops, node_budget, max_chains));
           }),
           py::arg("state"), py::arg("goal"), py::kw_only(), py::arg("max_hops") = 3, py::arg("node_budget") = 2000,
           py::arg("max_chains") = 8,
           (std::string("Chained plans from `state` toward `goal` (docs/algorithm.md, \"Chained plans\").\n") +
            kChainsDoc).c_str())
      .def("reinforce", held([](AnyLibrary& l, std::int64_t id) { l.reinforce(checked_id(id)); }), py::arg("id"),
           "weight += reinforce_amount, successes += 1. KeyError if unknown.")
      .def("weaken", held([](AnyLibrary& l, std::int64_t id) { return l.weaken(checked_id(id)); }), py::arg("id"),
           "weight *= weaken_factor, failures += 1; removes the sequence if its weight falls below\n"
           "drop_threshold. Returns whether it is still stored. KeyError if unknown.")
      .def("remove", held([](AnyLibrary& l, std::int64_t id) { l.remove(checked_id(id)); }), py::arg("id"),
           "Removes a sequence. KeyError if unknown.")
      .def("clear", held(&AnyLibrary::clear), "Removes every sequence (ids are still never reused).")
      .def("save", held([](const AnyLibrary& l, const py::object& path) { l.save(fspath(path)); }), py::arg("path"),
           "Writes the library to `path` atomically (docs/file-formats.md). OSError on failure.")
      .def_static("load", &load_library, py::arg("path"),
                  "Reads a library saved with save(). Raises ValueError for a damaged or foreign\n"
                  "file, OSError if it cannot be read or is not a regular file. The file is streamed,\n"
                  "never read whole, and may have been written at any width that holds its n_bits.")
      .def("to_bytes", held([](const AnyLibrary& l) { return to_pybytes(l.serialize()); }),
           "The library as the bytes save() writes (docs/file-formats.md).")
      .def_static("from_bytes", &library_from_bytes, py::arg("data"),
                  "A library from bytes made by to_bytes() (or read from a saved file). ValueError if\n"
                  "they are not a valid library file.")
      .def(py::pickle(held([](const AnyLibrary& l) { return to_pybytes(l.serialize()); }),
                      [](const py::bytes& data) { return library_from_bytes(data); }),
           "Pickles as its file bytes (so copy.deepcopy and multiprocessing work).")
      .def("__repr__", held([](const AnyLibrary& l) {
        return "SequenceLibrary(n_bits=" + std::to_string(l.n_bits()) + ", " + params_repr(l.params()) +
               ", size=" + std::to_string(l.size()) + ")";
      }));

  py::class_<AnyEngine, std::shared_ptr<AnyEngine>>(
      m, "Engine",
      "The S-Learning Engine: watches one state per observe(), stores the sequences that reach\n"
      "the goal and learns from the plans the Planner follows (docs/algorithm.md).")
      .def(py::init([](std::int64_t n_bits, std::int64_t max_length, double initial_weight, double reinforce_amount,
                       double weaken_factor, double drop_threshold, std::int64_t capacity, bool record,
                       std::int64_t recurrence_threshold, std::int64_t candidate_capacity, std::int64_t forget_after,
                       std::int64_t max_window, const py::object& record_view, const py::object& record_first_view) {
             const std::size_t bits = checked_n_bits(n_bits);
             auto engine = make_engine(bits,
                                       make_params(max_length, initial_weight, reinforce_amount, weaken_factor,
                                                   drop_threshold, capacity),
                                       make_recording(record, recurrence_threshold, candidate_capacity, forget_after,
                                                      max_window));
             if (!record_view.is_none() && !record)
               throw py::value_error("record_view is given but record is False (the view is for continual recording)");
             if (!record_view.is_none())
               engine->set_recording_view(record_first_view.is_none() ? record_view : record_first_view, record_view);
             else if (!record_first_view.is_none())
               throw py::value_error("record_first_view needs record_view (the mask of the other elements)");
             return engine;
           }),
           py::arg("n_bits"), py::arg("max_length") = 5, py::arg("initial_weight") = 1.0,
           py::arg("reinforce_amount") = 1.0, py::arg("weaken_factor") = 0.5, py::arg("drop_threshold") = 0.2,
           py::arg("capacity") = 0, py::arg("record") = false, py::arg("recurrence_threshold") = 2,
           py::arg("candidate_capacity") = 4096, py::arg("forget_after") = 0, py::arg("max_window") = 0,
           py::arg("record_view") = py::none(),
           py::arg("record_first_view") = py::none(),
           (std::string("An engine with an empty library. Raises ValueError naming a bad parameter.\n") + kParamsDoc +
            kRecordingDoc).c_str())
      .def_property_readonly("n_bits", held(&AnyEngine::n_bits), "Bits per state.")
      .def_property_readonly("max_length", held([](const AnyEngine& e) { return e.params().max_length; }),
                             "Longest sequence stored, and the number of states of history kept.")
      .def_property_readonly("params", held([](const AnyEngine& e) { return params_dict(e.params()); }),
                             "The learning parameters as a dict.")
      .def("observe", held(&AnyEngine::observe), py::arg("state"), py::arg("goal"),
           "Takes in the newest state and the current goal (a Goal, its masks, or None for no goal)\n"
           "and applies the learning rules. Returns the event: 'none', 'stored', 'following',\n"
           "'success' or 'failure'. A bad argument raises ValueError and changes nothing.")
      .def("plans",
           held([](const AnyEngine& e, const py::object& goal, bool include_failures) {
             return e.plans(*as_goal(goal), include_failures);
           }),
           py::arg("goal"), py::arg("include_failures") = false,
           "The library's plans from the last observed state (see SequenceLibrary.plans).\n"
           "RuntimeError if nothing has been observed since construction or reset_history().")
      .def("plan_table",
           held([](const AnyEngine& e, const py::object& goal, bool include_failures) {
             return e.plan_table(*as_goal(goal), include_failures);
           }),
           py::arg("goal"), py::arg("include_failures") = true,
           "The plans from the last observed state as a dict of arrays (see SequenceLibrary.plan_table).")
      .def("chains",
           held([](const AnyEngine& e, const py::object& goal, std::int64_t max_hops, std::int64_t node_budget,
              std::int64_t max_chains) {
             return e.chains(*as_goal(goal), make_limits(max_hops, node_budget, max_chains));
           }),
           py::arg("goal"), py::kw_only(), py::arg("max_hops") = 3, py::arg("node_budget") = 2000,
           py::arg("max_chains") = 8,
           (std::string("Chained plans from the last observed state (see SequenceLibrary.chains).\n"
                        "RuntimeError if nothing has been observed since construction or reset_history().\n") +
            kChainsDoc).c_str())
      .def_property_readonly("recording", held([](const AnyEngine& e) { return recording_dict(e.recording()); }),
                             "The recording parameters as a dict (record, recurrence_threshold,\n"
                             "candidate_capacity, forget_after, max_window).")
      .def_property_readonly("recorded", held(&AnyEngine::recorded),
                             "New sequences added to the library by continual recording (duplicates that\n"
                             "reinforced a stored sequence are not counted).")
      .def_property_readonly("recording_view", held(&AnyEngine::recording_view),
                             "None (windows of whole states), or a dict with the bool masks 'first' (a\n"
                             "recorded window's first element) and 'rest' (its other elements).")
      .def_property_readonly("candidate_count", held(&AnyEngine::candidate_count),
                             "Windows currently tracked by continual recording (<= candidate_capacity).")
      .def("follow", held([](AnyEngine& e, const std::shared_ptr<PyPlan>& plan) {
             e.follow(checked_id(plan->id), plan->steps_to_goal);
           }),
           py::arg("plan"),
           "Starts following `plan` (a Plan from plans()), expecting the goal within\n"
           "plan.steps_to_goal more states. Replaces any plan being followed, which is then neither\n"
           "reinforced nor weakened. KeyError if the sequence is gone; ValueError if its first\n"
           "element is not a subset of the current state; RuntimeError if nothing was observed.")
      .def("follow",
           held([](AnyEngine& e, std::int64_t plan_id, std::int64_t steps_to_goal) {
             e.follow(checked_id(plan_id), steps_to_goal);
           }),
           py::arg("plan_id"), py::arg("steps_to_goal"),
           "Starts following sequence `plan_id`, expecting the goal within `steps_to_goal`\n"
           "(1..length-1) more states. Errors as for follow(plan); ValueError for bad steps_to_goal.")
      .def("cancel", held(&AnyEngine::cancel), "Stops following the current plan, if any, without judging it.")
      .def_property_readonly("following", held(&AnyEngine::following), "Id of the plan being followed, or None.")
      .def_property_readonly("steps_followed", held(&AnyEngine::steps_followed),
                             "States observed since follow() (0 when no plan is followed).")
      .def("history", held(&AnyEngine::history), "The last max_length observed states, oldest first, as an (h, n_bits) bool array.")
      .def("reset_history", held(&AnyEngine::reset_history),
           "Forgets the history and the plan being followed (e.g. between episodes); keeps the library.")
      .def_property_readonly("library", held(&AnyEngine::library),
                             "The engine's SequenceLibrary: a live view (changes through it change the engine)\n"
                             "that keeps the engine's data alive.")
      .def("save", held([](const AnyEngine& e, const py::object& path) { e.save(fspath(path)); }), py::arg("path"),
           "Writes the engine (library, history, plan being followed) to `path` atomically.")
      .def_static("load", &load_engine, py::arg("path"),
                  "Reads an engine saved with save(). Raises ValueError for a damaged or foreign\n"
                  "file, OSError if it cannot be read or is not a regular file (streamed; any width\n"
                  "that holds its n_bits, as SequenceLibrary.load). An agent file (Agent.save) gives\n"
                  "the agent's engine.")
      .def("to_bytes", held([](const AnyEngine& e) { return to_pybytes(e.serialize()); }),
           "The engine as the bytes save() writes (docs/file-formats.md).")
      .def_static("from_bytes", &engine_from_bytes, py::arg("data"),
                  "An engine from bytes made by to_bytes() (or read from a saved file). ValueError if\n"
                  "they are not a valid engine file.")
      .def(py::pickle(held([](const AnyEngine& e) { return to_pybytes(e.serialize()); }),
                      [](const py::bytes& data) { return engine_from_bytes(data); }),
           "Pickles as its file bytes (so copy.deepcopy and multiprocessing work). A pickled\n"
           "library view (engine.library) comes back as a library of its own.")
      .def("__repr__", held([](AnyEngine& e) {
        const py::object following = e.following();
        return "Engine(n_bits=" + std::to_string(e.n_bits()) + ", " + params_repr(e.params()) +
               ", library_size=" + std::to_string(e.library()->size()) +
               ", following=" + py::repr(following).cast<std::string>() + ")";
      }));
}
