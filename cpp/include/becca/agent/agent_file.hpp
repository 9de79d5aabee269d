// The agent file (version 2): one file holding a whole Agent, written and read by C++ (and so
// by Python through the binding, NativeAgent.to_bytes / from_bytes / save / load). The layout,
// field by field, with its limits: docs/file-formats.md, "Agent files".
//
// What it holds is everything an Agent needs to continue exactly as if it had not been saved:
// the constructor's arguments (n_bits, the command mask, the goal and the hazard, the seed,
// every field of AgentConfig) and what the agent changed since (AgentSaved: the counters, the
// last event and decision, the PCG64 state, the Planner's state and caches, each part's saved
// state, and the engine as an engine file, persistence.hpp). Plus "extras": named byte strings
// that C++ keeps and hands back unread (Python's side keeps there what C++ does not know: the
// names of callables, a Planner written in Python and its state).
//
//   header   magic "BECCAAGT", u32 version (2), u32 width (64, 256 or 1024), u32 n_bits,
//            u64 body length
//   body     the arguments, the state, the engine file, the extras
//   trailer  u32 CRC-32 of everything before it
//
// A file is hostile input. Loading checks the magic, the version, the width, n_bits and the
// size the header promises before anything else, then the checksum, then reads each field with
// every count bounded by the bytes that are left and by a cap of its own, and what it allocates
// charged to a budget of 8 times the file's size plus 4 MiB (a std::bad_alloc anyway is an
// AgentFileError too), then
// makes the Agent with the file's arguments (AgentConfig::validate and the Agent's checks of the
// masks) and restores the state (Agent::restore checks it). Any problem: AgentFileError (a
// std::invalid_argument, so Python's ValueError) with a message naming what is wrong. Version 1
// (the JSON agent file Python wrote before version 2) is refused with a message naming it and
// saying what to do; a newer version is refused naming it.
//
// Saving to a path writes a temporary file and renames it over the target (as the engine's
// save does: persistence.hpp, write_atomically).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "becca/agent/agent.hpp"
#include "becca/core/persistence.hpp"  // becca::IoError

namespace becca::agent {

inline constexpr char kAgentFileMagic[8] = {'B', 'E', 'C', 'C', 'A', 'A', 'G', 'T'};
// Version 1 is Python's JSON agent file (python/becca_cpp/_agent_file.py, same magic); this
// build writes and reads version 2.
inline constexpr std::uint32_t kAgentFileVersion = 2;
inline constexpr std::size_t kAgentFileHeaderSize = 28;  // magic, version, width, n_bits, body length
// Extras: at most this many entries, keys of 1..kMaxExtraKey bytes, distinct.
inline constexpr std::size_t kMaxExtras = 1024;
inline constexpr std::size_t kMaxExtraKey = 256;

// A file (or buffer) that is not a valid agent file: the message names what is wrong.
class AgentFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Named byte strings kept beside the agent (C++ reads nothing in them).
using AgentFileExtras = std::map<std::string, std::vector<std::uint8_t>>;

// An Agent of any of the three widths.
using AnyAgent = std::variant<std::unique_ptr<Agent<64>>, std::unique_ptr<Agent<256>>, std::unique_ptr<Agent<1024>>>;

// What loading gives: the agent, at the width it was saved at, and the extras.
struct LoadedAgent {
  AnyAgent agent;
  AgentFileExtras extras;
};

// The header fields of an agent file (to check or to dispatch on the width before loading).
struct AgentFileHeader {
  std::uint32_t version = 0;
  std::uint32_t width = 0;
  std::uint32_t n_bits = 0;
  std::uint64_t body_length = 0;
};

// The bytes of an agent file of `agent` (between steps: it takes the agent's lock).
// std::invalid_argument for extras beyond the limits above.
template <std::size_t W>
std::vector<std::uint8_t> to_bytes(const Agent<W>& agent, const AgentFileExtras& extras = {});

// Writes the agent file to `path` through a temporary file and a rename. becca::IoError if it
// cannot be written (or `path` exists and is not a regular file); std::invalid_argument for an
// empty path or one with a NUL byte.
template <std::size_t W>
void save(const Agent<W>& agent, const std::string& path, const AgentFileExtras& extras = {});

// Checks the header of a file of `size` bytes starting with `data` (at least the header's
// bytes, or all there are): magic, version, width, n_bits and the size. AgentFileError if not.
AgentFileHeader check_agent_file_header(const std::uint8_t* data, std::size_t available, std::size_t size);

// The agent of an agent file held in memory. AgentFileError for anything invalid.
LoadedAgent from_bytes(const std::uint8_t* data, std::size_t size);
inline LoadedAgent from_bytes(const std::vector<std::uint8_t>& data) { return from_bytes(data.data(), data.size()); }

// The agent of the agent file at `path` (a regular file; its size is checked against its
// header before it is read). becca::IoError if it cannot be read, AgentFileError if invalid.
LoadedAgent load(const std::string& path);

// The same, at a width known in advance: AgentFileError if the file's width is another.
template <std::size_t W>
std::unique_ptr<Agent<W>> load_as(const std::string& path, AgentFileExtras* extras = nullptr);

extern template std::vector<std::uint8_t> to_bytes<64>(const Agent<64>&, const AgentFileExtras&);
extern template std::vector<std::uint8_t> to_bytes<256>(const Agent<256>&, const AgentFileExtras&);
extern template std::vector<std::uint8_t> to_bytes<1024>(const Agent<1024>&, const AgentFileExtras&);
extern template void save<64>(const Agent<64>&, const std::string&, const AgentFileExtras&);
extern template void save<256>(const Agent<256>&, const std::string&, const AgentFileExtras&);
extern template void save<1024>(const Agent<1024>&, const std::string&, const AgentFileExtras&);
extern template std::unique_ptr<Agent<64>> load_as<64>(const std::string&, AgentFileExtras*);
extern template std::unique_ptr<Agent<256>> load_as<256>(const std::string&, AgentFileExtras*);
extern template std::unique_ptr<Agent<1024>> load_as<1024>(const std::string&, AgentFileExtras*);

}  // namespace becca::agent
