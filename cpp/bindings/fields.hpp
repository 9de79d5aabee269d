// Parameter structs as Python classes, each driven by one table of its fields: the table
// gives the properties, the keyword arguments, the defaults shown in signatures, repr and
// to_dict. The checks stay in the struct's validate(); a table only converts values.
//
// Two kinds of table:
//   - Fields<T>: a list of (name, get, set, doc) with the conversion done in `set` (any value
//     shape: vectors, matrices, strings...). ArmParams uses it.
//   - Table<T, M...>: typed members (numbers and flags). Its keyword arguments are real
//     parameters of the C++ function (so the signature, and the generated stub, name and type
//     each one, with the struct's default), and it converts to a Fields<T> for the rest.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "common.hpp"

namespace becca_bindings {

namespace py = pybind11;

// --- Fields<T> -------------------------------------------------------------------------------

template <class T>
struct Field {
  std::string name;
  std::function<py::object(const T&)> get;
  std::function<void(T&, const py::handle&)> set;
  std::string doc;
};

template <class T>
using Fields = std::vector<Field<T>>;

template <class T>
const Field<T>* find_field(const Fields<T>& fields, const std::string& name) {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

template <class T>
std::vector<std::string> field_names(const Fields<T>& fields) {
  std::vector<std::string> names;
  for (const auto& f : fields) names.push_back(f.name);
  return names;
}

// Applies keyword arguments; an unknown name is a ValueError listing the known ones.
template <class T>
void apply_kwargs(const Fields<T>& fields, T& p, const py::kwargs& kwargs, const std::string& what) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const Field<T>* f = find_field(fields, name);
    if (!f) {
      std::string known;
      for (const auto& g : fields) known += (known.empty() ? "" : ", ") + g.name;
      throw py::value_error("unknown " + what + " '" + name + "'; known: " + known);
    }
    f->set(p, value);
  }
}

template <class T>
py::dict fields_dict(const Fields<T>& fields, const T& p) {
  py::dict d;
  for (const auto& f : fields) d[f.name.c_str()] = f.get(p);
  return d;
}

// "name=value, ..." with Python reprs.
template <class T>
std::string fields_repr(const Fields<T>& fields, const T& p) {
  std::string s;
  for (const auto& f : fields) s += (s.empty() ? "" : ", ") + f.name + "=" + py::repr(f.get(p)).template cast<std::string>();
  return s;
}

// Read-write properties of the fields (shown as Any: `set` converts), on a class held by
// value (T.__new__ alone: TypeError, see initialised()).
template <class T, class... Options>
void def_field_properties(py::class_<T, Options...>& cls, const Fields<T>* fields, const char* type_name) {
  for (const auto& field : *fields) {
    const Field<T>* f = &field;
    cls.def_property(
        f->name.c_str(), [f, type_name](py::handle p) { return f->get(initialised<T>(p, type_name)); },
        py::cpp_function([f, type_name](py::handle p, const py::object& v) { f->set(initialised<T>(p, type_name), v); },
                         py::is_method(cls), py::arg("value")),
        f->doc.c_str());
  }
}

// to_dict(), field_names(), validate() and __repr__ from the fields.
template <class T, class... Options>
void def_field_methods(py::class_<T, Options...>& cls, const Fields<T>* fields, const char* type_name) {
  cls.def(
         "to_dict", [fields, type_name](py::handle p) { return fields_dict(*fields, initialised<T>(p, type_name)); },
         "The fields as a dict (the keyword arguments of the constructor).")
      .def_static("field_names", [fields] { return field_names(*fields); }, "The names of the fields, in order.")
      .def(
          "validate", [type_name](py::handle p) { initialised<T>(p, type_name).validate(); },
          "Raise ValueError naming the first field that is out of range.")
      .def("__repr__", [fields, type_name](py::handle p) {
        return std::string(type_name) + "(" + fields_repr(*fields, initialised<T>(p, type_name)) + ")";
      });
}

template <class T, class... Options>
void def_fields(py::class_<T, Options...>& cls, const Fields<T>* fields, const char* type_name) {
  def_field_properties(cls, fields, type_name);
  def_field_methods(cls, fields, type_name);
}

// --- Table<T, M...> --------------------------------------------------------------------------

// The type a member is passed as from Python: unsigned counts as int64 (so a negative value
// is a ValueError naming the field, not a failed overload), numbers and flags as themselves.
template <class M>
using py_type = std::conditional_t<std::is_integral_v<M> && std::is_unsigned_v<M> && !std::is_same_v<M, bool>,
                                   std::int64_t, M>;

template <class T, class M>
struct Member {
  const char* name;
  M T::*ptr;
  const char* doc;

  void assign(T& p, py_type<M> v) const {
    if constexpr (std::is_same_v<py_type<M>, M>) {
      p.*ptr = v;
    } else {
      if (v < 0) throw py::value_error(std::string(name) + " must not be negative, got " + std::to_string(v));
      p.*ptr = static_cast<M>(v);
    }
  }
  py_type<M> value(const T& p) const { return static_cast<py_type<M>>(p.*ptr); }
};

template <class T, class M>
constexpr Member<T, M> member(const char* name, M T::*ptr, const char* doc) {
  return {name, ptr, doc};
}

template <class T, class... M>
struct Table {
  std::tuple<Member<T, M>...> members;

  // A T from one value per member (in table order), checked by T::validate().
  T make(py_type<M>... values) const {
    T p;
    std::apply([&](const auto&... m) { (m.assign(p, values), ...); }, members);
    p.validate();  // std::invalid_argument -> ValueError
    return p;
  }

  // py::arg(name) = default, one per member, for a .def's extras.
  auto args() const {
    const T defaults{};
    return std::apply([&](const auto&... m) { return std::make_tuple((py::arg(m.name) = m.value(defaults))...); },
                      members);
  }

  // "    name: doc\n" per member: the parameter list of a docstring.
  std::string doc() const {
    std::string s;
    std::apply([&](const auto&... m) { ((s += std::string("    ") + m.name + ": " + m.doc + "\n"), ...); }, members);
    return s;
  }

  Fields<T> fields() const {
    Fields<T> out;
    std::apply(
        [&](const auto&... m) {
          (out.push_back(Field<T>{m.name, [m](const T& p) { return py::cast(m.value(p)); },
                                  [m](T& p, const py::handle& v) {
                                    using V = decltype(m.value(p));
                                    if constexpr (std::is_same_v<V, bool>) {
                                      if (!py::isinstance<py::bool_>(v))
                                        throw py::value_error(std::string(m.name) + ": expected True or False");
                                    } else if constexpr (std::is_integral_v<V>) {
                                      if (py::isinstance<py::bool_>(v) || !PyIndex_Check(v.ptr()))
                                        throw py::value_error(std::string(m.name) + ": expected an int");
                                    } else if (py::isinstance<py::bool_>(v) || !PyNumber_Check(v.ptr())) {
                                      throw py::value_error(std::string(m.name) + ": expected a number");
                                    }
                                    try {
                                      m.assign(p, py::cast<V>(v));
                                    } catch (const py::cast_error&) {
                                      throw py::value_error(std::string(m.name) + ": out of range");
                                    }
                                  },
                                  m.doc}),
           ...);
        },
        members);
    return out;
  }
};

template <class T, class... M>
constexpr Table<T, M...> table(Member<T, M>... members) {
  return {std::make_tuple(members...)};
}

// A callable for .def taking (Pre..., one value per member of `t`) that calls
// f(pre..., T made from the values): a function whose keyword arguments are a struct's fields.
// Pair it with t.args() after the py::arg of each Pre.
template <class... Pre, class T, class... M, class F>
auto with_params(const Table<T, M...>& t, F f) {
  return [t, f](Pre... pre, py_type<M>... values) { return f(std::forward<Pre>(pre)..., t.make(values...)); };
}

// Binds T as a Python class `name`: T(*, field=default, ...) (keyword-only, validated), the
// fields as properties, to_dict, field_names, validate, repr, equality and pickling.
template <class T, class... M>
py::class_<T> bind_table(py::module_& m, const char* name, const Table<T, M...>& t, const std::string& doc) {
  static const Fields<T> fields = t.fields();
  static const std::string class_doc = doc + "\n\nFields (keyword arguments):\n" + t.doc();
  py::class_<T> cls(m, name, class_doc.c_str());
  std::apply(
      [&](auto&&... a) {
        cls.def(py::init([t](py_type<M>... values) { return t.make(values...); }), py::kw_only(), a...,
                "Validated: ValueError naming the first field out of range.");
      },
      t.args());
  // Typed properties, one per member (the setter converts as the constructor does).
  std::apply(
      [&](const auto&... mem) {
        (cls.def_property(
             mem.name, [mem, name](py::handle p) { return mem.value(initialised<T>(p, name)); },
             py::cpp_function(
                 [mem, name](py::handle p, decltype(mem.value(std::declval<const T&>())) v) {
                   mem.assign(initialised<T>(p, name), v);
                 },
                 py::is_method(cls), py::arg("value")),
             mem.doc),
         ...);
      },
      t.members);
  def_field_methods(cls, &fields, name);
  cls.def(
         "__eq__",
         [name](py::handle a, const py::handle& b) {
           if (!py::isinstance<T>(b)) return false;
           return fields_dict(fields, initialised<T>(a, name)).equal(fields_dict(fields, initialised<T>(b, name)));
         },
         py::arg("other"))
      .def(py::pickle([name](py::handle p) { return fields_dict(fields, initialised<T>(p, name)); },
                      [](const py::dict& d) {
                        T p;
                        for (const auto& [key, value] : d) {
                          const Field<T>* f = find_field(fields, py::str(key).cast<std::string>());
                          if (!f) throw py::value_error("unknown field '" + py::str(key).cast<std::string>() + "'");
                          f->set(p, value);
                        }
                        p.validate();
                        return p;
                      }),
           py::arg("state"));
  cls.attr("__hash__") = py::none();
  return cls;
}

}  // namespace becca_bindings
