// Saving and loading sequence libraries and engines (byte layout: docs/file-formats.md).
//
// Files are versioned, little-endian, and end in a CRC-32 of everything before it. Loading
// checks everything (magic, version, width, checksum, parameters, every count, length, id,
// bound and bit) and throws becca::FormatError on any problem; it builds a fresh object, so a
// bad file never leaves a half-loaded one. A file loads into any width W >= its n_bits.
// Loading from a path streams the file (it is never held whole in memory) and refuses
// anything but a regular file. Saving writes a temporary file next to the target, flushes it
// to the disk, renames it over the target and flushes the directory, so a crash or power cut
// mid-save leaves the old file intact; it refuses a target that exists but is not a regular
// file (a symlink, a device), and removes the temporary files of saves that were killed.
// The file functions use POSIX calls (stat, open, fsync, rename).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "becca/core/checksum.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/sequence_library.hpp"
#include "becca/core/state.hpp"

namespace becca {

// A file (or buffer) that is not a valid library or engine file of the expected width.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that cannot be opened, read, written or renamed.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Version of library files, and of engine files whose recorder is in its default state
// (recording never configured or used): those are byte for byte the original version 1.
inline constexpr std::uint32_t kFormatVersion = 1;
// Engine files with a recording section (recording parameters, counters, candidate table).
inline constexpr std::uint32_t kEngineRecordingFormatVersion = 2;
// Engine files whose recorder has a view (recorder.hpp): version 2 plus the two view masks.
// Readers accept engine versions 1, 2 and 3 (a version 1 engine loads with recording off, a
// version 2 engine with no view); each engine is written in the oldest version that holds it.
inline constexpr std::uint32_t kEngineViewFormatVersion = 3;
inline constexpr char kLibraryMagic[8] = {'B', 'E', 'C', 'C', 'A', 'L', 'I', 'B'};
inline constexpr char kEngineMagic[8] = {'B', 'E', 'C', 'C', 'A', 'E', 'N', 'G'};
inline constexpr std::size_t kHeaderSize = 20;  // magic, version, width, n_bits
// Widest state a file may hold, in bits (files hold states of 64..kMaxFileWidth bits, in
// multiples of 64). A file is read into any width W >= its n_bits, not only its own width.
inline constexpr std::size_t kMaxFileWidth = 1024;

enum class FileKind { library, engine };

struct FileHeader {
  FileKind kind = FileKind::library;
  std::uint32_t version = 0;
  std::uint32_t width = 0;   // W: bits per stored state
  std::uint32_t n_bits = 0;  // bits in use
};

namespace detail {

class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void raw(const char* data, std::size_t n) { bytes_.insert(bytes_.end(), data, data + n); }
  template <std::size_t W>
  void state(const State<W>& s) {
    for (const std::uint64_t word : to_words<W>(s)) u64(word);
  }
  void words(const std::uint64_t* w, std::size_t n) {
    for (std::size_t j = 0; j < n; ++j) u64(w[j]);
  }
  std::vector<std::uint8_t> finish() {
    u32(crc32(bytes_.data(), bytes_.size()));
    return std::move(bytes_);
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Reads the little-endian fields of a file, either from memory or streamed from a file. In
// stream mode the bytes are read in chunks (a file is never held whole in memory) and their
// CRC-32 is accumulated as they go, to be compared with the trailer at the end.
class ByteReader {
 public:
  // `size` bytes at `data`.
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  // The next `size` bytes of `stream`.
  ByteReader(std::istream& stream, std::size_t size) : size_(size), stream_(&stream), chunk_(kChunkSize) {}

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  // Words (64 bits) per stored state in this file: the file's width / 64 (set from the header).
  std::size_t state_words() const { return state_words_; }
  void set_state_words(std::size_t n) { state_words_ = n; }
  // CRC-32 of the bytes read so far (stream mode).
  std::uint32_t crc() const { return crc_; }

  void need(std::size_t n, const char* what) const {
    if (n > remaining())
      throw FormatError(std::string("file truncated: ") + what + " needs " + std::to_string(n) + " bytes at offset " +
                        std::to_string(pos_) + ", " + std::to_string(remaining()) + " left");
  }
  void bytes(std::uint8_t* out, std::size_t n, const char* what) {
    need(n, what);
    if (stream_ == nullptr) {
      std::memcpy(out, data_ + pos_, n);
      pos_ += n;
      return;
    }
    while (n > 0) {
      if (chunk_pos_ == chunk_end_) refill();
      const std::size_t k = std::min(n, chunk_end_ - chunk_pos_);
      std::memcpy(out, chunk_.data() + chunk_pos_, k);
      chunk_pos_ += k;
      pos_ += k;
      out += k;
      n -= k;
    }
  }
  // Reads (and checksums) everything left, e.g. to tell a damaged file from a malformed one.
  void skip_rest() {
    std::uint8_t sink[4096];
    while (remaining() > 0) bytes(sink, std::min(sizeof sink, remaining()), "rest");
  }
  std::uint8_t u8(const char* what) {
    std::uint8_t b;
    bytes(&b, 1, what);
    return b;
  }
  std::uint32_t u32(const char* what) {
    std::uint8_t b[4];
    bytes(b, 4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[i]) << (8 * i);
    return v;
  }
  std::uint64_t u64(const char* what) {
    std::uint8_t b[8];
    bytes(b, 8, what);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[i]) << (8 * i);
    return v;
  }
  double f64(const char* what) {
    const std::uint64_t bits = u64(what);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  void words(std::uint64_t* out, std::size_t n, const char* what) {
    need(8 * n, what);
    for (std::size_t j = 0; j < n; ++j) out[j] = u64(what);
  }

 private:
  static constexpr std::size_t kChunkSize = 1 << 16;

  void refill() {
    const std::size_t want = std::min(chunk_.size(), size_ - pos_);
    stream_->read(reinterpret_cast<char*>(chunk_.data()), static_cast<std::streamsize>(want));
    const auto got = static_cast<std::size_t>(stream_->gcount());
    if (got != want) throw IoError("error while reading the file (it changed or shrank while being read)");
    crc_ = crc32(chunk_.data(), got, crc_);
    chunk_pos_ = 0;
    chunk_end_ = got;
  }

  const std::uint8_t* data_ = nullptr;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::size_t state_words_ = 0;
  std::istream* stream_ = nullptr;
  std::vector<std::uint8_t> chunk_;
  std::size_t chunk_pos_ = 0, chunk_end_ = 0;
  std::uint32_t crc_ = 0;
};

// Checks that no bit at or above n_bits is set in a state given as `n_words` words.
inline void check_fits_words(const std::uint64_t* words, std::size_t n_words, std::size_t n_bits,
                             const std::string& what) {
  for (std::size_t j = 0; j < n_words; ++j) {
    const std::size_t first_bit = 64 * j;
    std::uint64_t allowed = ~std::uint64_t{0};
    if (first_bit >= n_bits) allowed = 0;
    else if (n_bits - first_bit < 64) allowed = (std::uint64_t{1} << (n_bits - first_bit)) - 1;
    if (words[j] & ~allowed) throw FormatError(what + " has a bit set at or above n_bits = " + std::to_string(n_bits));
  }
}

template <std::size_t W>
void check_fits(const std::uint64_t* words, std::size_t n_bits, const std::string& what) {
  check_fits_words(words, kWordsPerState<W>, n_bits, what);
}

// Reads one state of the file's width into kWordsPerState<W> words. The file may be wider
// than W (a file written at a larger width than its n_bits needs): the words beyond W are
// then zero, since n_bits <= W and no bit at or above n_bits may be set.
template <std::size_t W>
void read_state_words(ByteReader& in, std::size_t n_bits, std::uint64_t* out, const std::string& what) {
  std::uint64_t words[kMaxFileWidth / 64];
  const std::size_t n = in.state_words();
  in.words(words, n, what.c_str());
  check_fits_words(words, n, n_bits, what);
  for (std::size_t j = 0; j < kWordsPerState<W>; ++j) out[j] = j < n ? words[j] : 0;
}

template <std::size_t W>
State<W> read_state(ByteReader& in, std::size_t n_bits, const std::string& what) {
  StateWords<W> words{};
  read_state_words<W>(in, n_bits, words.data(), what);
  return from_words<W>(words.data());
}

// Header checks shared by both kinds; `data` holds the whole file.
inline FileHeader parse_header(const std::uint8_t* data, std::size_t size) {
  if (size < kHeaderSize)
    throw FormatError("file truncated: " + std::to_string(size) + " bytes, the header alone needs " +
                      std::to_string(kHeaderSize));
  FileHeader header;
  if (std::memcmp(data, kLibraryMagic, 8) == 0) header.kind = FileKind::library;
  else if (std::memcmp(data, kEngineMagic, 8) == 0) header.kind = FileKind::engine;
  else throw FormatError("not a becca library or engine file (bad magic bytes)");
  ByteReader in(data + 8, size - 8);
  header.version = in.u32("format version");
  header.width = in.u32("width");
  header.n_bits = in.u32("n_bits");
  if (header.kind == FileKind::engine &&
      (header.version == kEngineRecordingFormatVersion || header.version == kEngineViewFormatVersion))
    return header;
  if (header.version != kFormatVersion)
    throw FormatError("unsupported format version " + std::to_string(header.version) + " (this build reads version " +
                      std::to_string(kFormatVersion) + ", and " + std::to_string(kEngineRecordingFormatVersion) + " and " +
                      std::to_string(kEngineViewFormatVersion) + " for engine files)");
  return header;
}

inline const char* kind_name(FileKind kind) { return kind == FileKind::library ? "library" : "engine"; }

// Header checks for loading into width W: kind, width (any multiple of 64 up to
// kMaxFileWidth) and n_bits (1..min(width, W)).
template <std::size_t W>
void check_header(const FileHeader& header, FileKind expected) {
  if (header.kind != expected)
    throw FormatError(std::string("this is an ") + kind_name(header.kind) + " file, expected a " + kind_name(expected) +
                      " file");
  if (header.width < 64 || header.width > kMaxFileWidth || header.width % 64 != 0)
    throw FormatError("the file holds " + std::to_string(header.width) + "-bit states; widths are multiples of 64 up to " +
                      std::to_string(kMaxFileWidth));
  if (header.n_bits < 1 || header.n_bits > header.width)
    throw FormatError("n_bits in the file is " + std::to_string(header.n_bits) + ", must be between 1 and its width " +
                      std::to_string(header.width));
  if (header.n_bits > W)
    throw FormatError("the file has n_bits " + std::to_string(header.n_bits) + ", more than this width " +
                      std::to_string(W) + " holds");
}

// Validates header, width, kind and checksum of a file held in memory; returns a reader
// positioned after the header whose size excludes the CRC trailer.
template <std::size_t W>
ByteReader open_payload(const std::uint8_t* data, std::size_t size, FileKind expected, FileHeader& header) {
  header = parse_header(data, size);
  check_header<W>(header, expected);
  if (size < kHeaderSize + 4) throw FormatError("file truncated: no room for the checksum");
  std::uint32_t stored = 0;
  for (int i = 0; i < 4; ++i) stored |= static_cast<std::uint32_t>(data[size - 4 + i]) << (8 * i);
  if (crc32(data, size - 4) != stored) throw FormatError("checksum mismatch: the file is corrupted or truncated");
  ByteReader in(data + kHeaderSize, size - 4 - kHeaderSize);
  in.set_state_words(header.width / 64);
  return in;
}

template <std::size_t W>
class LibraryCodec {
 public:
  static constexpr std::size_t kWords = kWordsPerState<W>;

  // Everything after the header (params, ids, sequences).
  static void write_body(ByteWriter& out, const SequenceLibrary<W>& lib) {
    const LearningParams& p = lib.params_;
    out.u32(static_cast<std::uint32_t>(p.max_length));
    out.f64(p.initial_weight);
    out.f64(p.reinforce_amount);
    out.f64(p.weaken_factor);
    out.f64(p.drop_threshold);
    out.u64(p.capacity);
    out.u64(lib.next_id_);
    out.u64(lib.size());
    std::vector<std::size_t> slots(lib.size());
    for (std::size_t s = 0; s < slots.size(); ++s) slots[s] = s;
    lib.sort_slots_by_id(slots);
    std::uint64_t first[kWords];
    for (const std::size_t slot : slots) {
      out.u64(lib.records_[slot].id);
      out.u32(static_cast<std::uint32_t>(lib.records_[slot].length));
      out.f64(lib.records_[slot].weight);
      out.u64(lib.uses_[slot]);
      out.u64(lib.successes_[slot]);
      out.u64(lib.failures_[slot]);
      lib.first_element(slot, first);
      out.words(first, kWords);
      out.words(lib.rest_element(slot, 1), (lib.records_[slot].length - 1) * kWords);
    }
  }

  static SequenceLibrary<W> read_body(ByteReader& in, std::size_t n_bits) {
    LearningParams p;
    p.max_length = in.u32("max_length");
    p.initial_weight = in.f64("initial_weight");
    p.reinforce_amount = in.f64("reinforce_amount");
    p.weaken_factor = in.f64("weaken_factor");
    p.drop_threshold = in.f64("drop_threshold");
    const std::uint64_t capacity = in.u64("capacity");
    if (capacity > SIZE_MAX) throw FormatError("capacity in the file does not fit this platform");
    p.capacity = static_cast<std::size_t>(capacity);
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      throw FormatError(std::string("invalid parameters in the file: ") + e.what());
    }
    SequenceLibrary<W> lib(p, n_bits);
    const std::uint64_t next_id = in.u64("next_id");
    if (next_id > kMaxId)
      throw FormatError("next_id " + std::to_string(next_id) + " is above the largest id " + std::to_string(kMaxId));
    const std::uint64_t count = in.u64("sequence count");
    // Smallest record: id, length, weight, 3 counters, 2 states (of the file's width).
    const std::size_t min_record = 8 + 4 + 8 + 3 * 8 + 2 * 8 * in.state_words();
    if (count > in.remaining() / min_record)
      throw FormatError("sequence count " + std::to_string(count) + " does not fit in the remaining " +
                        std::to_string(in.remaining()) + " bytes");
    if (p.capacity != 0 && count > p.capacity)
      throw FormatError("the file holds " + std::to_string(count) + " sequences, more than its capacity " +
                        std::to_string(p.capacity));
    std::vector<std::uint64_t> words(p.max_length * kWords);
    for (std::uint64_t n = 0; n < count; ++n) {
      const std::string what = "sequence record " + std::to_string(n);
      const std::uint64_t id = in.u64("sequence id");
      if (id >= next_id) throw FormatError(what + ": id " + std::to_string(id) + " is not below next_id " + std::to_string(next_id));
      if (n > 0 && id <= lib.records_.back().id) throw FormatError(what + ": ids are not strictly ascending");
      const std::uint32_t length = in.u32("sequence length");
      if (length < 2 || length > p.max_length)
        throw FormatError(what + ": length " + std::to_string(length) + " is not between 2 and max_length " +
                          std::to_string(p.max_length));
      const double weight = in.f64("weight");
      if (!(weight >= 0.0) || !std::isfinite(weight)) throw FormatError(what + ": weight is not a finite number >= 0");
      SequenceInfo counters;
      counters.uses = in.u64("uses");
      counters.successes = in.u64("successes");
      counters.failures = in.u64("failures");
      if (counters.uses > kMaxCount || counters.successes > kMaxCount || counters.failures > kMaxCount)
        throw FormatError(what + ": a counter is above " + std::to_string(kMaxCount));
      for (std::uint32_t i = 0; i < length; ++i)
        read_state_words<W>(in, n_bits, words.data() + i * kWords, what + " state " + std::to_string(i));
      const std::uint64_t hash = SequenceLibrary<W>::content_hash(words.data(), length);
      if (lib.find_identical(words.data(), length, hash) != lib.size())
        throw FormatError(what + ": duplicates an earlier sequence");
      lib.insert(id, words.data(), length, weight, counters, hash);
    }
    lib.next_id_ = next_id;
    return lib;
  }
};

template <std::size_t W>
class EngineCodec {
 public:
  static void write_body(ByteWriter& out, const Engine<W>& engine) {
    LibraryCodec<W>::write_body(out, engine.library_);
    out.u32(static_cast<std::uint32_t>(engine.history_.size()));
    for (const State<W>& s : engine.history_) out.state<W>(s);
    out.u8(engine.expectation_ ? 1 : 0);
    if (engine.expectation_) {
      const Expectation<W>& e = *engine.expectation_;
      out.u64(e.plan_id);
      out.u32(static_cast<std::uint32_t>(e.steps_to_goal));
      out.u32(static_cast<std::uint32_t>(e.plan.size()));
      for (const State<W>& s : e.plan) out.state<W>(s);
      out.u32(static_cast<std::uint32_t>(e.observed.size()));
      for (const State<W>& s : e.observed) out.state<W>(s);
    }
  }

  // Whether the engine needs the version 2 recording section: anything but a recorder in its
  // default state (so engines that never use recording keep writing version 1 files).
  static bool has_recording_state(const Engine<W>& engine) {
    const Recorder<W>& r = engine.recorder_;
    return r.params() != RecordingParams{} || r.step_ != 0 || r.recorded_ != 0 || r.candidate_count() != 0 ||
           r.view_.has_value();
  }

  static std::uint32_t version_for(const Engine<W>& engine) {
    if (engine.recorder_.view_ || engine.recorder_.params().max_window != 0) return kEngineViewFormatVersion;
    return has_recording_state(engine) ? kEngineRecordingFormatVersion : kFormatVersion;
  }

  // Version 3 section, after the recording section: max_window, a view flag, and the view's
  // first and rest masks when the flag is 1.
  static void write_view(ByteWriter& out, const Engine<W>& engine) {
    out.u64(engine.recorder_.params().max_window);
    out.u8(engine.recorder_.view_ ? 1 : 0);
    if (!engine.recorder_.view_) return;
    out.state<W>(engine.recorder_.view_->first);
    out.state<W>(engine.recorder_.view_->rest);
  }

  static void read_view(ByteReader& in, Engine<W>& engine, std::size_t n_bits) {
    const std::uint64_t max_window = in.u64("max_window");
    if (max_window == 1 || max_window > kMaxSequenceLength)
      throw FormatError("max_window " + std::to_string(max_window) + " is not 0 or 2.." +
                        std::to_string(kMaxSequenceLength));
    engine.recorder_.params_.max_window = static_cast<std::size_t>(max_window);
    const std::uint8_t has_view = in.u8("view flag");
    if (has_view > 1) throw FormatError("view flag must be 0 or 1");
    if (has_view == 0) return;
    RecordingView<W> view;
    view.first = read_state<W>(in, n_bits, "recording view first mask");
    view.rest = read_state<W>(in, n_bits, "recording view rest mask");
    if (view.first.none()) throw FormatError("recording view first mask has no bit set");
    engine.recorder_.view_ = view;  // directly: set_view would clear the candidates just read
  }

  // Version 2 section, after the version 1 body.
  static void write_recording(ByteWriter& out, const Engine<W>& engine) {
    const Recorder<W>& r = engine.recorder_;
    const RecordingParams& p = r.params();
    out.u8(p.enabled ? 1 : 0);
    out.u64(p.recurrence_threshold);
    out.u64(p.candidate_capacity);
    out.u64(p.forget_after);
    out.u64(r.step_);
    out.u64(r.recorded_);
    const auto candidates = r.candidates();  // least recently seen first
    out.u64(candidates.size());
    for (const auto& c : candidates) {
      out.u64(c.hash);
      out.u64(c.count);
      out.u64(c.last_seen);
    }
  }

  static void read_recording(ByteReader& in, Engine<W>& engine) {
    RecordingParams p;
    const std::uint8_t enabled = in.u8("recording flag");
    if (enabled > 1) throw FormatError("recording flag must be 0 or 1");
    p.enabled = enabled == 1;
    const std::uint64_t threshold = in.u64("recurrence_threshold");
    const std::uint64_t capacity = in.u64("candidate_capacity");
    if (threshold > SIZE_MAX || capacity > SIZE_MAX) throw FormatError("recording parameters do not fit this platform");
    p.recurrence_threshold = static_cast<std::size_t>(threshold);
    p.candidate_capacity = static_cast<std::size_t>(capacity);
    p.forget_after = in.u64("forget_after");
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      throw FormatError(std::string("invalid recording parameters in the file: ") + e.what());
    }
    Recorder<W> r(p);
    r.step_ = in.u64("recording step");
    r.recorded_ = in.u64("recorded count");
    if (r.step_ > kMaxCount || r.recorded_ > kMaxCount)
      throw FormatError("recording step or recorded count is above " + std::to_string(kMaxCount));
    const std::uint64_t count = in.u64("candidate count");
    if (count > in.remaining() / 24)
      throw FormatError("candidate count " + std::to_string(count) + " does not fit in the remaining " +
                        std::to_string(in.remaining()) + " bytes");
    if (count > p.candidate_capacity)
      throw FormatError("the file holds " + std::to_string(count) + " candidates, more than candidate_capacity " +
                        std::to_string(p.candidate_capacity));
    std::uint64_t previous_seen = 0;
    for (std::uint64_t n = 0; n < count; ++n) {
      const std::string what = "candidate " + std::to_string(n);
      typename Recorder<W>::Candidate c;
      c.hash = in.u64("candidate hash");
      c.count = in.u64("candidate sightings");
      c.last_seen = in.u64("candidate last seen");
      if (c.count < 1 || c.count >= p.recurrence_threshold)
        throw FormatError(what + ": sightings " + std::to_string(c.count) + " not between 1 and recurrence_threshold - 1");
      if (c.last_seen > r.step_ || c.last_seen < previous_seen)
        throw FormatError(what + ": last seen step out of order or after the recording step");
      previous_seen = c.last_seen;
      if (r.has_candidate(c.hash)) throw FormatError(what + ": duplicates an earlier candidate");
      r.push_front(c);  // the file lists least recently seen first; the list keeps the newest in front
    }
    engine.recorder_ = std::move(r);
  }

  static Engine<W> read_body(ByteReader& in, std::size_t n_bits, std::uint32_t version = kFormatVersion) {
    Engine<W> engine = read_v1_body(in, n_bits);
    if (version >= kEngineRecordingFormatVersion) read_recording(in, engine);
    if (version >= kEngineViewFormatVersion) read_view(in, engine, n_bits);
    return engine;
  }

  static Engine<W> read_v1_body(ByteReader& in, std::size_t n_bits) {
    Engine<W> engine(LearningParams{}, n_bits);
    engine.library_ = LibraryCodec<W>::read_body(in, n_bits);
    const std::size_t max_length = engine.params().max_length;
    const std::uint32_t history = in.u32("history length");
    if (history > max_length)
      throw FormatError("history holds " + std::to_string(history) + " states, more than max_length " +
                        std::to_string(max_length));
    for (std::uint32_t i = 0; i < history; ++i)
      engine.history_.push_back(read_state<W>(in, n_bits, "history state " + std::to_string(i)));
    const std::uint8_t has_expectation = in.u8("expectation flag");
    if (has_expectation > 1) throw FormatError("expectation flag must be 0 or 1");
    if (has_expectation) {
      Expectation<W> e;
      e.plan_id = in.u64("followed plan id");
      if (e.plan_id >= engine.library_.next_id()) throw FormatError("followed plan id was never issued");
      if (history == 0) throw FormatError("a plan is followed but the history is empty");
      e.steps_to_goal = in.u32("steps_to_goal");
      const std::uint32_t plan_length = in.u32("followed plan length");
      if (plan_length < 2 || plan_length > max_length)
        throw FormatError("followed plan length " + std::to_string(plan_length) + " is not between 2 and max_length");
      if (e.steps_to_goal < 1 || e.steps_to_goal > plan_length - 1)
        throw FormatError("steps_to_goal " + std::to_string(e.steps_to_goal) + " is not between 1 and plan length - 1");
      for (std::uint32_t i = 0; i < plan_length; ++i)
        e.plan.push_back(read_state<W>(in, n_bits, "followed plan state " + std::to_string(i)));
      const std::uint32_t observed = in.u32("observed count");
      // Between observes the plan has neither succeeded nor failed, so 1 <= observed <= k.
      if (observed < 1 || observed > e.steps_to_goal)
        throw FormatError("observed count " + std::to_string(observed) + " is not between 1 and steps_to_goal");
      for (std::uint32_t i = 0; i < observed; ++i)
        e.observed.push_back(read_state<W>(in, n_bits, "observed state " + std::to_string(i)));
      engine.expectation_ = std::move(e);
    }
    return engine;
  }
};

// --- Paths and files (POSIX) ------------------------------------------------------------------

// Throws std::invalid_argument for a path no file can have: empty, or with a NUL byte (the
// C library would silently cut the path there).
inline void check_path(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("the path is empty");
  if (path.find('\0') != std::string::npos)
    throw std::invalid_argument("the path contains a NUL byte: '" + path.substr(0, path.find('\0')) + "\\0...'");
}

inline std::string errno_text() { return std::strerror(errno); }

inline const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a named pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// An open file to read, checked to be a regular file; its size in bytes.
struct InputFile {
  std::ifstream stream;
  std::size_t size = 0;
};

inline void open_input(const std::string& path, InputFile& file) {
  check_path(path);
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) throw IoError("cannot open '" + path + "' for reading: " + errno_text());
  if (!S_ISREG(info.st_mode))
    throw IoError("cannot load '" + path + "': it is " + file_type_name(info.st_mode) + ", not a regular file");
  file.stream.open(path, std::ios::binary);
  if (!file.stream) throw IoError("cannot open '" + path + "' for reading");
  file.size = static_cast<std::size_t>(info.st_size);
}

// Temporary files of a save are named ".<name>.becca-tmp-<pid>-<random>" beside the target;
// one left by a save that was killed (its process is gone) is removed by the next save to
// the same target.
inline std::string temp_prefix(const std::string& name) { return "." + name + ".becca-tmp-"; }

inline void remove_stale_temps(const std::string& dir, const std::string& name) {
  const std::string prefix = temp_prefix(name);
  DIR* listing = ::opendir(dir.c_str());
  if (listing == nullptr) return;
  std::vector<std::string> stale;
  while (const dirent* entry = ::readdir(listing)) {
    const std::string entry_name = entry->d_name;
    if (entry_name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = entry_name.substr(prefix.size());
    char* end = nullptr;
    const long pid = std::strtol(rest.c_str(), &end, 10);
    if (pid <= 0 || end == rest.c_str() || *end != '-') continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) stale.push_back(dir + "/" + entry_name);
  }
  ::closedir(listing);
  for (const std::string& path : stale) ::unlink(path.c_str());
}

// Writes `bytes` to a temporary file beside `path`, flushes it to the disk (fsync), renames it
// over `path` and flushes the directory, so after a crash or power cut `path` holds either the
// old or the new content. Refuses (IoError) a target that exists but is not a regular file
// (a symbolic link, a device, a directory, ...): replacing it would destroy something that is
// not a saved file. Throws std::invalid_argument for an empty path or one with a NUL byte.
inline void write_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  check_path(path);
  struct stat info;
  if (::lstat(path.c_str(), &info) == 0) {
    if (!S_ISREG(info.st_mode))
      throw IoError("refusing to save to '" + path + "': it is " + file_type_name(info.st_mode) +
                    ", not a regular file");
  } else if (errno != ENOENT) {
    throw IoError("cannot save to '" + path + "': " + errno_text());
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.empty() || name == "." || name == "..")
    throw IoError("cannot save to '" + path + "': it names a directory, not a file");
  remove_stale_temps(dir, name);

  std::random_device entropy;
  const std::string tmp = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + temp_prefix(name) +
                          std::to_string(::getpid()) + "-" + std::to_string(entropy());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError("cannot open '" + tmp + "' for writing: " + errno_text());
  auto fail = [&](const std::string& what) {
    const std::string reason = errno_text();
    ::unlink(tmp.c_str());
    throw IoError(what + ": " + reason);
  };
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail("error while writing '" + tmp + "'");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("cannot flush '" + tmp + "' to the disk");
  }
  if (::close(fd) != 0) fail("error while closing '" + tmp + "'");
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename '" + tmp + "' to '" + path + "'");
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {  // the rename is done; a directory that cannot be flushed is not an error
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

// Loads a file by streaming it: header first, then the body field by field, the CRC-32
// accumulated on the way and compared with the trailer at the end. Memory use is that of the
// object built, never that of the whole file; a file whose counts promise more than it holds
// is refused before anything is allocated for them. A body that does not parse is reported as
// a checksum mismatch when the checksum does not match either (the file was damaged), so the
// errors are the same as for deserialize_*.
template <class T, class Parse>
T load_streamed(const std::string& path, FileKind expected, Parse parse) {
  InputFile file;
  open_input(path, file);
  if (file.size < kHeaderSize)
    throw FormatError("file truncated: " + std::to_string(file.size) + " bytes, the header alone needs " +
                      std::to_string(kHeaderSize));
  if (file.size < kHeaderSize + 4) throw FormatError("file truncated: no room for the checksum");
  ByteReader in(file.stream, file.size - 4);
  std::uint8_t header_bytes[kHeaderSize];
  in.bytes(header_bytes, kHeaderSize, "header");
  FileHeader header = parse_header(header_bytes, kHeaderSize);
  int trailer_ok = -1;  // -1: not read yet
  auto check_trailer = [&] {
    if (trailer_ok < 0) {
      std::uint8_t trailer[4];
      file.stream.read(reinterpret_cast<char*>(trailer), 4);
      if (file.stream.gcount() != 4) throw IoError("error while reading '" + path + "'");
      std::uint32_t stored = 0;
      for (int i = 0; i < 4; ++i) stored |= static_cast<std::uint32_t>(trailer[i]) << (8 * i);
      trailer_ok = stored == in.crc() ? 1 : 0;
    }
    return trailer_ok == 1;
  };
  try {
    T value = parse(in, header);
    if (in.remaining() != 0)
      throw FormatError(std::to_string(in.remaining()) + " unexpected bytes after the last record");
    if (!check_trailer()) throw FormatError("checksum mismatch: the file is corrupted or truncated");
    return value;
  } catch (const FormatError&) {
    if (trailer_ok < 0) {
      in.skip_rest();
      if (!check_trailer()) throw FormatError("checksum mismatch: the file is corrupted or truncated");
    }
    throw;
  }
}

}  // namespace detail

// --- In memory -----------------------------------------------------------------------------

template <std::size_t W>
std::vector<std::uint8_t> serialize(const SequenceLibrary<W>& library) {
  detail::ByteWriter out;
  out.raw(kLibraryMagic, 8);
  out.u32(kFormatVersion);
  out.u32(static_cast<std::uint32_t>(W));
  out.u32(static_cast<std::uint32_t>(library.n_bits()));
  detail::LibraryCodec<W>::write_body(out, library);
  return out.finish();
}

template <std::size_t W>
std::vector<std::uint8_t> serialize(const Engine<W>& engine) {
  detail::ByteWriter out;
  const std::uint32_t version = detail::EngineCodec<W>::version_for(engine);
  out.raw(kEngineMagic, 8);
  out.u32(version);
  out.u32(static_cast<std::uint32_t>(W));
  out.u32(static_cast<std::uint32_t>(engine.n_bits()));
  detail::EngineCodec<W>::write_body(out, engine);
  if (version >= kEngineRecordingFormatVersion) detail::EngineCodec<W>::write_recording(out, engine);
  if (version >= kEngineViewFormatVersion) detail::EngineCodec<W>::write_view(out, engine);
  return out.finish();
}

// Throws FormatError on anything but a complete, valid library file of width W.
template <std::size_t W>
SequenceLibrary<W> deserialize_library(const std::uint8_t* data, std::size_t size) {
  FileHeader header;
  detail::ByteReader in = detail::open_payload<W>(data, size, FileKind::library, header);
  SequenceLibrary<W> library = detail::LibraryCodec<W>::read_body(in, header.n_bits);
  if (in.remaining() != 0) throw FormatError(std::to_string(in.remaining()) + " unexpected bytes after the last record");
  return library;
}

template <std::size_t W>
Engine<W> deserialize_engine(const std::uint8_t* data, std::size_t size) {
  FileHeader header;
  detail::ByteReader in = detail::open_payload<W>(data, size, FileKind::engine, header);
  Engine<W> engine = detail::EngineCodec<W>::read_body(in, header.n_bits, header.version);
  if (in.remaining() != 0) throw FormatError(std::to_string(in.remaining()) + " unexpected bytes after the last record");
  return engine;
}

// Kind, version, width and n_bits of a serialized library or engine (to pick W before
// loading). Throws FormatError if the header is missing, has bad magic or an unknown version.
inline FileHeader read_header(const std::uint8_t* data, std::size_t size) { return detail::parse_header(data, size); }

// --- Files -----------------------------------------------------------------------------------

template <std::size_t W>
void save(const SequenceLibrary<W>& library, const std::string& path) {
  detail::write_atomically(path, serialize<W>(library));
}

template <std::size_t W>
void save(const Engine<W>& engine, const std::string& path) {
  detail::write_atomically(path, serialize<W>(engine));
}

// Throws IoError if the file cannot be read (or is not a regular file), FormatError if it is
// not a valid library file with n_bits <= W, std::invalid_argument for a path with a NUL byte.
// The file is streamed (see detail::load_streamed); it may have been written at any width.
template <std::size_t W>
SequenceLibrary<W> load_library(const std::string& path) {
  return detail::load_streamed<SequenceLibrary<W>>(
      path, FileKind::library, [](detail::ByteReader& in, const FileHeader& header) {
        detail::check_header<W>(header, FileKind::library);
        in.set_state_words(header.width / 64);
        return detail::LibraryCodec<W>::read_body(in, header.n_bits);
      });
}

template <std::size_t W>
Engine<W> load_engine(const std::string& path) {
  return detail::load_streamed<Engine<W>>(path, FileKind::engine, [](detail::ByteReader& in, const FileHeader& header) {
    detail::check_header<W>(header, FileKind::engine);
    in.set_state_words(header.width / 64);
    return detail::EngineCodec<W>::read_body(in, header.n_bits, header.version);
  });
}

// Reads only the header of a file: which kind, version, width and n_bits it holds.
inline FileHeader read_file_header(const std::string& path) {
  detail::InputFile file;
  detail::open_input(path, file);
  std::uint8_t bytes[kHeaderSize] = {};
  file.stream.read(reinterpret_cast<char*>(bytes), kHeaderSize);
  return detail::parse_header(bytes, static_cast<std::size_t>(file.stream.gcount()));
}

extern template std::vector<std::uint8_t> serialize<64>(const SequenceLibrary<64>&);
extern template std::vector<std::uint8_t> serialize<256>(const SequenceLibrary<256>&);
extern template std::vector<std::uint8_t> serialize<1024>(const SequenceLibrary<1024>&);
extern template std::vector<std::uint8_t> serialize<64>(const Engine<64>&);
extern template std::vector<std::uint8_t> serialize<256>(const Engine<256>&);
extern template std::vector<std::uint8_t> serialize<1024>(const Engine<1024>&);
extern template SequenceLibrary<64> deserialize_library<64>(const std::uint8_t*, std::size_t);
extern template SequenceLibrary<256> deserialize_library<256>(const std::uint8_t*, std::size_t);
extern template SequenceLibrary<1024> deserialize_library<1024>(const std::uint8_t*, std::size_t);
extern template Engine<64> deserialize_engine<64>(const std::uint8_t*, std::size_t);
extern template Engine<256> deserialize_engine<256>(const std::uint8_t*, std::size_t);
extern template Engine<1024> deserialize_engine<1024>(const std::uint8_t*, std::size_t);

}  // namespace becca
