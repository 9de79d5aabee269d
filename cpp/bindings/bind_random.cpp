// PCG64Random: becca::agent::PCG64 (numpy's seeding and PCG64, random.hpp) for Python. The
// binding translates Python ints (of any size) to 32-bit seed words and 128-bit halves, and
// numpy's state dict to PCG64State; the algorithms are the C++ library's.
#include "random_state.hpp"
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "becca/agent/random.hpp"
#include "common.hpp"

namespace py = pybind11;

namespace {

using becca::agent::PCG64;
using becca::agent::PCG64State;
using becca::agent::SeedSequence;
using becca::agent::uint128;
using becca_bindings::Annotated;
using becca_bindings::held;

// The Python types the signatures (and the generated stub) show for the converted arguments.
struct RandomSeedName {
  static constexpr auto name = py::detail::const_name(
      "typing.SupportsIndex | collections.abc.Sequence[typing.SupportsIndex] | None");
};
struct IndexName {
  static constexpr auto name = py::detail::const_name("typing.SupportsIndex");
};
struct SizeName {
  static constexpr auto name = py::detail::const_name("typing.SupportsIndex | None");
};
struct StateName {
  static constexpr auto name = py::detail::const_name("dict[str, typing.Any]");
};
struct FloatsName {
  static constexpr auto name = py::detail::const_name("float | numpy.typing.NDArray[numpy.float64]");
};
struct RawName {
  static constexpr auto name = py::detail::const_name("int | numpy.typing.NDArray[numpy.uint64]");
};
using SeedArg = Annotated<RandomSeedName>;
using IndexArg = Annotated<IndexName>;
using SizeArg = Annotated<SizeName>;
using StateArg = Annotated<StateName>;
using Floats = Annotated<FloatsName>;
using Raw = Annotated<RawName>;

// An int-like object (int, numpy integer; not bool) as a Python int, else TypeError naming `what`.
py::int_ as_int(py::handle value, const std::string& what, const std::string& expected) {
  PyObject* number = nullptr;
  if (!py::isinstance<py::bool_>(value) && PyIndex_Check(value.ptr())) {
    number = PyNumber_Index(value.ptr());
    if (number == nullptr) PyErr_Clear();  // e.g. a numpy array of more than one element
  }
  if (number == nullptr) throw py::type_error(what + ": expected " + expected + ", got " + std::string(py::repr(value)));
  return py::reinterpret_steal<py::int_>(number);
}

bool is_negative(const py::int_& value) { return value < py::int_(0); }

// numpy's cut of a non-negative int into 32-bit words, least significant first (0 is one word).
void append_words(const py::int_& value, std::vector<std::uint32_t>& words) {
  const py::int_ mask(0xffffffffU), shift(32), zero(0);
  py::object rest = value;
  do {
    words.push_back((rest & mask).cast<std::uint32_t>());
    rest = rest >> shift;
  } while (rest > zero);
}

std::vector<std::uint32_t> seed_words(py::handle seed) {
  const std::string expected = "an int >= 0, a sequence of ints >= 0, or None";
  std::vector<std::uint32_t> words;
  // A numpy array is a sequence (its __index__ fails), a numpy scalar or 0-d array an int.
  const bool numpy_like = py::hasattr(seed, "ndim");
  const bool scalar = numpy_like ? py::getattr(seed, "ndim").cast<py::ssize_t>() == 0
                                 : PyIndex_Check(seed.ptr()) || py::isinstance<py::bool_>(seed);
  if (scalar) {
    const py::int_ value = as_int(seed, "seed", expected);
    if (is_negative(value)) throw py::value_error("seed: expected an int >= 0, got " + std::string(py::str(value)));
    append_words(value, words);
    return words;
  }
  if (!numpy_like && (py::isinstance<py::str>(seed) || py::isinstance<py::bytes>(seed) ||
                      !py::isinstance<py::sequence>(seed)))
    throw py::type_error("seed: expected " + expected + ", got " + std::string(py::repr(seed)));
  for (py::handle element : py::iter(seed)) {
    const py::int_ value = as_int(element, "seed", expected);
    if (is_negative(value))
      throw py::value_error("seed: expected ints >= 0 in the sequence, got " + std::string(py::str(value)));
    append_words(value, words);
  }
  return words;  // an empty sequence is numpy's empty entropy
}

py::int_ to_python(uint128 value) {
  return py::reinterpret_steal<py::int_>(
      ((py::int_(becca::agent::high_half(value)) << py::int_(64)) | py::int_(becca::agent::low_half(value))).release());
}

// A Python int in [0, 2^128) as a uint128, else ValueError/TypeError naming `what`.
uint128 to_uint128(py::handle value, const std::string& what) {
  const py::int_ number = as_int(value, what, "an int in [0, 2**128)");
  const py::object limit = py::int_(1) << py::int_(128);
  if (is_negative(number) || !(number < limit))
    throw py::value_error(what + ": expected an int in [0, 2**128), got " + std::string(py::str(number)));
  const py::int_ mask(0xffffffffffffffffULL);
  const auto low = (number & mask).cast<std::uint64_t>();
  const auto high = ((number >> py::int_(64)) & mask).cast<std::uint64_t>();
  return becca::agent::make_uint128(high, low);
}

py::dict state_dict(const PCG64& generator) {
  const PCG64State& s = generator.state();
  py::dict inner;
  inner["state"] = to_python(s.state);
  inner["inc"] = to_python(s.inc);
  py::dict out;
  out["bit_generator"] = "PCG64";
  out["state"] = inner;
  out["has_uint32"] = static_cast<int>(s.has_uint32);
  out["uinteger"] = s.uinteger;
  return out;
}

py::object item(const py::dict& d, const char* name, const std::string& where) {
  if (!d.contains(name)) throw py::value_error("state: " + where + " has no key '" + name + "'");
  return d[name];
}

// numpy's PCG64 state dict as a PCG64State (extra keys are ignored, as numpy does).
PCG64State from_state_dict(py::handle value) {
  if (!py::isinstance<py::dict>(value))
    throw py::type_error("state: expected a dict like numpy's PCG64().state, got " + std::string(py::repr(value)));
  const auto d = py::reinterpret_borrow<py::dict>(value);
  const py::object kind = item(d, "bit_generator", "the dict");
  if (!py::isinstance<py::str>(kind) || kind.cast<std::string>() != "PCG64")
    throw py::value_error("state: bit_generator must be 'PCG64', got " + std::string(py::repr(kind)));
  const py::object inner_object = item(d, "state", "the dict");
  if (!py::isinstance<py::dict>(inner_object))
    throw py::type_error("state['state']: expected a dict with 'state' and 'inc'");
  const auto inner = py::reinterpret_borrow<py::dict>(inner_object);
  PCG64State s;
  s.state = to_uint128(item(inner, "state", "state['state']"), "state['state']['state']");
  s.inc = to_uint128(item(inner, "inc", "state['state']"), "state['state']['inc']");
  const py::int_ has = as_int(item(d, "has_uint32", "the dict"), "state['has_uint32']", "0 or 1");
  if (!(has.equal(py::int_(0)) || has.equal(py::int_(1))))
    throw py::value_error("state['has_uint32']: expected 0 or 1, got " + std::string(py::str(has)));
  s.has_uint32 = has.equal(py::int_(1));
  const py::int_ half = as_int(item(d, "uinteger", "the dict"), "state['uinteger']", "an int in [0, 2**32)");
  if (is_negative(half) || !(half < py::int_(std::uint64_t{1} << 32)))
    throw py::value_error("state['uinteger']: expected an int in [0, 2**32), got " + std::string(py::str(half)));
  s.uinteger = half.cast<std::uint32_t>();
  return s;
}

std::shared_ptr<PCG64> make_generator(py::handle seed) {
  if (seed.is_none()) return std::make_shared<PCG64>(PCG64::from_fresh_entropy());
  return std::make_shared<PCG64>(SeedSequence(seed_words(seed)));
}

py::ssize_t checked_size(py::handle size) {
  const py::int_ n = as_int(size, "size", "an int >= 0 or None");
  if (is_negative(n) || !(n < py::int_(std::int64_t{1} << 40)))
    throw py::value_error("size: expected an int in [0, 2**40), got " + std::string(py::str(n)));
  return n.cast<py::ssize_t>();
}

Floats draw_random(PCG64& generator, py::handle size) {
  if (size.is_none()) return {py::float_(generator.random())};
  py::array_t<double> out(checked_size(size));
  double* data = out.mutable_data();
  for (py::ssize_t i = 0; i < out.shape(0); ++i) data[i] = generator.random();
  return {std::move(out)};
}

Raw draw_raw(PCG64& generator, py::handle size) {
  if (size.is_none()) return {py::int_(generator.next64())};
  py::array_t<std::uint64_t> out(checked_size(size));
  std::uint64_t* data = out.mutable_data();
  for (py::ssize_t i = 0; i < out.shape(0); ++i) data[i] = generator.next64();
  return {std::move(out)};
}

std::shared_ptr<PCG64> generator_from_state(py::handle state) {
  return std::make_shared<PCG64>(PCG64::from_state(from_state_dict(state)));
}

void advance(PCG64& generator, py::handle delta) {
  // numpy's convention: delta modulo 2**128 (Python's & gives that for negative ints too)
  const py::int_ steps = as_int(delta, "delta", "an int");
  const py::object mask = (py::int_(1) << py::int_(128)) - py::int_(1);
  generator.advance(to_uint128(steps & mask, "delta"));
}

std::shared_ptr<PCG64> jumped(const PCG64& generator, py::handle jumps) {
  const py::int_ n = as_int(jumps, "jumps", "an int >= 0");
  const py::object limit = py::int_(1) << py::int_(64);
  if (is_negative(n) || !(n < limit))
    throw py::value_error("jumps: expected an int in [0, 2**64), got " + std::string(py::str(n)));
  return std::make_shared<PCG64>(generator.jumped(n.cast<std::uint64_t>()));
}

}  // namespace

namespace becca_bindings {
py::dict pcg64_state_dict(const PCG64& generator) { return state_dict(generator); }
PCG64State pcg64_state_from_dict(py::handle value) { return from_state_dict(value); }
}  // namespace becca_bindings

void bind_random(py::module_& m) {
  py::class_<PCG64, std::shared_ptr<PCG64>> generator(
      m, "PCG64Random",
      "numpy's default random generator (np.random.default_rng(seed): SeedSequence seeding, the PCG64\n"
      "bit generator, Generator.random()) written anew in C++ (becca::agent::PCG64): for the same seed\n"
      "or state it draws numpy's numbers bit for bit. It is the generator of the C++ learner (issue 34);\n"
      "its state is numpy's PCG64 state dict, so a numpy Generator's state continues here and back.\n"
      "Not thread-safe on its own (as numpy's); pickles and copies by its state.");
  generator
      .def(py::init([](const SeedArg& seed) { return make_generator(seed.obj); }),
           py::arg("seed") = SeedArg{py::none()},
           "A generator seeded as np.random.default_rng(seed): an int >= 0 (any size), a sequence of\n"
           "them, or None (128 bits from the operating system).")
      .def_static("from_state", [](const StateArg& state) { return generator_from_state(state.obj); },
                  py::arg("state"), "A generator continuing from numpy's PCG64 state dict (bit_generator.state).")
      .def("random", held([](PCG64& g, const SizeArg& size) { return draw_random(g, size.obj); }),
           py::arg("size") = SizeArg{py::none()},
           "Generator.random(): a float in [0, 1) (53 random bits), or a float64 array of `size` of them.")
      .def("random_raw", held([](PCG64& g, const SizeArg& size) { return draw_raw(g, size.obj); }),
           py::arg("size") = SizeArg{py::none()},
           "PCG64.random_raw(): the next 64-bit output as an int, or a uint64 array of `size` of them.")
      .def("advance", held([](PCG64& g, const IndexArg& delta) { advance(g, delta.obj); }), py::arg("delta"),
           "PCG64.advance(delta): jump delta steps ahead (modulo 2**128); a buffered 32-bit half is dropped.")
      .def("jumped", held([](const PCG64& g, const IndexArg& jumps) { return jumped(g, jumps.obj); }),
           py::arg("jumps") = IndexArg{py::int_(1)},
           "PCG64.jumped(jumps): a new generator jumps * 210306068529402873165736369884012333109 steps\n"
           "ahead (jumps < 2**64).")
      .def_property("state", held([](const PCG64& g) { return state_dict(g); }),
                    py::cpp_function(held([](PCG64& g, const StateArg& state) { g.set_state(from_state_dict(state.obj)); }),
                                     py::is_method(generator), py::arg("state")),
                    "numpy's PCG64 state dict: {'bit_generator': 'PCG64', 'state': {'state', 'inc'}, 'has_uint32',\n"
                    "'uinteger'}. Setting it checks every field (ValueError/TypeError naming it).")
      .def(py::pickle(held([](const PCG64& g) { return state_dict(g); }),
                      [](const py::dict& state) { return generator_from_state(state); }),
           py::arg("state"), "Pickles as its state dict (so copy.deepcopy and multiprocessing work).")
      .def("__repr__", held([](const PCG64& g) {
             return "PCG64Random(state=" + std::string(py::str(to_python(g.state().state))) + ")";
           }));
}
