// Saving, loading and pickling of SequenceLibrary and Engine (docs/file-formats.md), and the
// module's file writer for the agent file. Methods are added to the classes bound by
// bind_library.cpp and bind_engine.cpp. Saving and loading release the GIL.
#include <pybind11/pybind11.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "becca/agent/agent_file.hpp"
#include "becca/core/persistence.hpp"
#include "common.hpp"
#include "library.hpp"

namespace py = pybind11;
using namespace becca_bindings;

namespace {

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

// n_bits of a file or of bytes: the width that carries it is the one a new object of n_bits
// gets, whatever width the file was written at, so goals made for n_bits fit it.
void check_file_n_bits(const becca::FileHeader& header, const char* where) {
  if (header.n_bits < 1 || header.n_bits > kMaxBits)
    throw becca::FormatError(std::string("n_bits in the ") + where + " is " + std::to_string(header.n_bits) +
                             ", must be between 1 and " + std::to_string(kMaxBits));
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

py::bytes to_pybytes(const std::vector<std::uint8_t>& bytes) {
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// The header of serialized bytes, with n_bits checked; `kind` is what the caller expects.
becca::FileHeader header_of_bytes(const std::string& data, becca::FileKind kind) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  const becca::FileHeader header = becca::read_header(bytes, data.size());
  if (header.kind != kind)
    throw becca::FormatError(std::string("these are the bytes of ") +
                             (header.kind == becca::FileKind::engine ? "an engine" : "a library") + ", expected " +
                             (kind == becca::FileKind::engine ? "an engine" : "a library"));
  check_file_n_bits(header, "bytes");
  return header;
}

std::shared_ptr<PyLibrary> load_library(const py::object& path_obj) {
  const std::string path = fspath(path_obj);
  const becca::FileHeader header = header_of(path);
  if (header.kind != becca::FileKind::library)
    throw becca::FormatError("'" + path + "' is an engine file; load it with Engine.load");
  check_file_n_bits(header, "file");
  return at_width(header.n_bits, [&](auto width) {
    py::gil_scoped_release release;
    return wrap_library(becca::load_library<decltype(width)::value>(path));
  });
}

std::shared_ptr<PyLibrary> library_from_bytes(const py::bytes& data_obj) {
  const std::string data = data_obj;
  const becca::FileHeader header = header_of_bytes(data, becca::FileKind::library);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  return at_width(header.n_bits, [&](auto width) {
    py::gil_scoped_release release;
    return wrap_library(becca::deserialize_library<decltype(width)::value>(bytes, data.size()));
  });
}

std::shared_ptr<PyEngine> engine_from_bytes(const py::bytes& data_obj) {
  const std::string data = data_obj;
  const becca::FileHeader header = header_of_bytes(data, becca::FileKind::engine);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  return at_width(header.n_bits, [&](auto width) {
    py::gil_scoped_release release;
    return wrap_engine(becca::deserialize_engine<decltype(width)::value>(bytes, data.size()));
  });
}

// The engine inside an agent file (docs/file-formats.md, "Agent file"; written by Agent.save:
// version 1 or 2), or null if `path` is not one. The container's lengths are checked against the file's size
// before the engine (checksummed on its own) is read.
std::shared_ptr<PyEngine> engine_of_agent_file(const std::string& path) {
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
  if (version == 2) {
    // The C++ agent's file (agent_file.hpp): read and checked whole, then its engine taken out.
    file.stream.close();
    py::gil_scoped_release release;
    becca::agent::LoadedAgent loaded = becca::agent::load(path);
    return std::visit([](auto& agent) { return wrap_engine(std::move(agent->engine())); }, loaded.agent);
  }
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

std::shared_ptr<PyEngine> load_engine(const py::object& path_obj) {
  const std::string path = fspath(path_obj);
  check_loadable(path);
  if (auto engine = engine_of_agent_file(path)) return engine;
  const becca::FileHeader header = header_of(path);
  if (header.kind != becca::FileKind::engine)
    throw becca::FormatError("'" + path + "' is a library file; load it with SequenceLibrary.load");
  check_file_n_bits(header, "file");
  return at_width(header.n_bits, [&](auto width) {
    py::gil_scoped_release release;
    return wrap_engine(becca::load_engine<decltype(width)::value>(path));
  });
}

// The file bytes of a library view or an engine, with the GIL released and the lock held.
std::vector<std::uint8_t> library_bytes(const PyLibrary& l) {
  return l.visit([](const auto& v) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(*v.mutex);
    return becca::serialize(*v.library);
  });
}
std::vector<std::uint8_t> engine_bytes(const PyEngine& e) {
  return e.visit([](const auto& s) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(s.mutex());
    return becca::serialize(s.engine());
  });
}

}  // namespace

void bind_persistence(py::module_& m) {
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

  auto library = py::reinterpret_borrow<py::class_<PyLibrary, std::shared_ptr<PyLibrary>>>(m.attr("SequenceLibrary"));
  library
      .def("save",
           held([](const PyLibrary& l, const py::object& path) {
             const std::string target = fspath(path);
             l.visit([&](const auto& v) {
               py::gil_scoped_release release;
               std::lock_guard<std::mutex> lock(*v.mutex);
               becca::save(*v.library, target);
             });
           }),
           py::arg("path"), "Writes the library to `path` atomically (docs/file-formats.md). OSError on failure.")
      .def_static("load", &load_library, py::arg("path"),
                  "Reads a library saved with save(). Raises ValueError for a damaged or foreign\n"
                  "file, OSError if it cannot be read or is not a regular file. The file is streamed,\n"
                  "never read whole, and may have been written at any width that holds its n_bits.")
      .def("to_bytes", held([](const PyLibrary& l) { return to_pybytes(library_bytes(l)); }),
           "The library as the bytes save() writes (docs/file-formats.md).")
      .def_static("from_bytes", &library_from_bytes, py::arg("data"),
                  "A library from bytes made by to_bytes() (or read from a saved file). ValueError if\n"
                  "they are not a valid library file.")
      .def(py::pickle(held([](const PyLibrary& l) { return to_pybytes(library_bytes(l)); }),
                      [](const py::bytes& data) { return library_from_bytes(data); }),
           py::arg("state"), "Pickles as its file bytes (so copy.deepcopy and multiprocessing work).");

  auto engine = py::reinterpret_borrow<py::class_<PyEngine, std::shared_ptr<PyEngine>>>(m.attr("Engine"));
  engine
      .def("save",
           held([](const PyEngine& e, const py::object& path) {
             const std::string target = fspath(path);
             e.visit([&](const auto& s) {
               py::gil_scoped_release release;
               std::lock_guard<std::mutex> lock(s.mutex());
               becca::save(s.engine(), target);
             });
           }),
           py::arg("path"),
           "Writes the engine to `path` atomically: its library, history and plan being followed,\n"
           "and its recording (parameters, candidate table, recording view). docs/file-formats.md.")
      .def_static("load", &load_engine, py::arg("path"),
                  "Reads an engine saved with save(). Raises ValueError for a damaged or foreign\n"
                  "file, OSError if it cannot be read or is not a regular file (streamed; any width\n"
                  "that holds its n_bits, as SequenceLibrary.load). An agent file (Agent.save) gives\n"
                  "the agent's engine.")
      .def("to_bytes", held([](const PyEngine& e) { return to_pybytes(engine_bytes(e)); }),
           "The engine as the bytes save() writes (docs/file-formats.md).")
      .def_static("from_bytes", &engine_from_bytes, py::arg("data"),
                  "An engine from bytes made by to_bytes() (or read from a saved file). ValueError if\n"
                  "they are not a valid engine file.")
      .def(py::pickle(held([](const PyEngine& e) { return to_pybytes(engine_bytes(e)); }),
                      [](const py::bytes& data) { return engine_from_bytes(data); }),
           py::arg("state"), "Pickles as its file bytes (so copy.deepcopy and multiprocessing work). A pickled\n"
           "library view (engine.library) comes back as a library of its own.");
}
