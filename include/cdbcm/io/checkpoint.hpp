#pragma once
// Restart checkpoints: a small binary archive of plain data.
//
// File layout (all integers little-endian, values stored as their raw in-memory bytes, so a
// checkpoint is only readable by a build for the same architecture):
//   offset  0  8 bytes  magic "CDBCMCK1"
//           8  u32      format version (checkpoint_format_version)
//          12  u32      reserved, 0
//          16  u64      FNV-1a 64 hash of the run's fingerprint text (e.g. its config as JSON)
//          24  u64      payload size P in bytes
//          32  P bytes  payload, written by the objects' serialize(archive&) members in order
//      32 + P  u64      FNV-1a 64 of the 32 + P bytes before it
// The reader loads the whole file, checks size, magic, version, checksum and fingerprint before
// handing out any value, and throws cdbcm::input_error naming the file on the first mismatch, so
// a truncated, corrupt or foreign checkpoint is rejected before any state is changed.
//
// One interface for both directions: an object writes
//   template <class Archive> void serialize(Archive& ar) { ar.io(a_); ar.io(b_); }
// and checkpoint_writer::io reads the member while checkpoint_reader::io overwrites it.
// Supported: plain-data values (trivially copyable types, and standard-layout, trivially
// destructible aggregates of them such as Eigen's fixed-size vectors; never pointers or spans),
// std::vector of them, std::vector<std::vector<...>>, std::string, and any type with a
// serialize(Archive&) member, alone or in a std::vector.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "cdbcm/error.hpp"

namespace cdbcm::io {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian raw bytes");

inline constexpr char checkpoint_magic[8] = {'C', 'D', 'B', 'C', 'M', 'C', 'K', '1'};
/// 2: the solver method and its subspace interval joined the simulation's parameter tag.
/// 3: the bodies made of wall material and the applied forces (simulation::set_wall_material,
///    set_applied_force) follow the plane walls.
inline constexpr std::uint32_t checkpoint_format_version = 4;
inline constexpr std::size_t checkpoint_header_size = 32;

/// FNV-1a 64 of `bytes`, continuing from `h`.
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

namespace detail {

template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};

/// Plain data stored as its bytes: no pointers, no owning members.
template <class T>
inline constexpr bool plain_data = !std::is_pointer_v<T> && !std::is_member_pointer_v<T> &&
                                   (std::is_trivially_copyable_v<T> ||
                                    (std::is_standard_layout_v<T> && std::is_trivially_destructible_v<T>));

template <class T, class Archive>
concept self_serializing = requires(T& t, Archive& ar) {
  t.serialize(ar);
};

}  // namespace detail

/// Collects the payload in memory; finish() writes the whole file to a stream (for example the
/// callback of write_file_atomically).
class checkpoint_writer {
 public:
  /// False: serialize() functions shared by writer and reader test it to size containers.
  static constexpr bool loading = false;

  /// A writer for a run identified by `fingerprint` (the reader refuses another run's file).
  explicit checkpoint_writer(std::string_view fingerprint) : fingerprint_(fnv1a64(fingerprint)) {}

  /// Appends value: plain data as bytes, vectors and strings with their length, and types with
  /// a serialize(archive) member through it.
  template <class T>
  void io(const T& value) {
    using U = std::remove_cv_t<T>;
    if constexpr (detail::self_serializing<U, checkpoint_writer>) {
      const_cast<U&>(value).serialize(*this);  // serialize() only reads when saving
    } else if constexpr (std::is_same_v<U, std::string>) {
      io(static_cast<std::uint64_t>(value.size()));
      payload_.append(value);
    } else if constexpr (detail::is_std_vector<U>::value) {
      using E = typename U::value_type;
      io(static_cast<std::uint64_t>(value.size()));
      if constexpr (detail::plain_data<E> && !detail::self_serializing<E, checkpoint_writer>) {
        bytes(value.data(), value.size() * sizeof(E));
      } else {
        for (const auto& e : value) io(e);
      }
    } else {
      static_assert(detail::plain_data<U>, "checkpoint_writer: not plain data and no serialize member");
      bytes(&value, sizeof(U));
    }
  }

  /// Payload size so far (bytes).
  std::size_t size() const { return payload_.size(); }

  /// Writes header, payload and checksum to `out`.
  void finish(std::ostream& out) const {
    const std::string head = header();
    std::uint64_t sum = fnv1a64(head);
    sum = fnv1a64(payload_, sum);
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    out.write(payload_.data(), static_cast<std::streamsize>(payload_.size()));
    out.write(reinterpret_cast<const char*>(&sum), sizeof sum);
  }

  /// The header and the first `payload_bytes` of the payload, without checksum: what a crash
  /// part-way through finish() leaves behind (for tests of the crash handling).
  void write_partial(std::ostream& out, std::size_t payload_bytes) const {
    const std::string head = header();
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    out.write(payload_.data(), static_cast<std::streamsize>(std::min(payload_bytes, payload_.size())));
  }

  /// The complete file as a string.
  std::string contents() const {
    std::string s = header();
    std::uint64_t sum = fnv1a64(s);
    sum = fnv1a64(payload_, sum);
    s += payload_;
    s.append(reinterpret_cast<const char*>(&sum), sizeof sum);
    return s;
  }

 private:
  void bytes(const void* p, std::size_t n) {
    if (n > 0) payload_.append(static_cast<const char*>(p), n);
  }
  std::string header() const {
    std::string h(checkpoint_magic, sizeof checkpoint_magic);
    const auto put = [&](auto v) { h.append(reinterpret_cast<const char*>(&v), sizeof v); };
    put(checkpoint_format_version);
    put(std::uint32_t{0});
    put(fingerprint_);
    put(static_cast<std::uint64_t>(payload_.size()));
    return h;
  }

  std::uint64_t fingerprint_;
  std::string payload_;
};

/// Reads a checkpoint file completely and verifies it; io() then overwrites values in the order
/// they were written. Every failure is a cdbcm::input_error whose field is the file name.
class checkpoint_reader {
 public:
  /// True: serialize() functions resize containers before reading into them.
  static constexpr bool loading = true;

  /// Reads `file` and checks it was written for `fingerprint`.
  checkpoint_reader(const std::filesystem::path& file, std::string_view fingerprint) : name_(file.string()) {
    std::ifstream in(file, std::ios::binary);
    if (!in) fail("cannot be opened for reading");
    data_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) fail("read error");
    verify(fingerprint);
  }
  /// Verifies the checkpoint held in `contents` (`name` is used in messages).
  checkpoint_reader(std::string contents, std::string name, std::string_view fingerprint)
      : name_(std::move(name)), data_(std::move(contents)) {
    verify(fingerprint);
  }

  /// Overwrites value with the next item, read as checkpoint_writer::io wrote it.
  template <class T>
  void io(T& value) {
    static_assert(!std::is_const_v<T>, "checkpoint_reader::io needs a modifiable value");
    if constexpr (detail::self_serializing<T, checkpoint_reader>) {
      value.serialize(*this);
    } else if constexpr (std::is_same_v<T, std::string>) {
      const std::size_t n = count(1);
      value.assign(data_.data() + pos_, n);
      pos_ += n;
    } else if constexpr (detail::is_std_vector<T>::value) {
      using E = typename T::value_type;
      if constexpr (detail::plain_data<E> && !detail::self_serializing<E, checkpoint_reader>) {
        const std::size_t n = count(sizeof(E));
        value.resize(n);
        if (n > 0) std::memcpy(static_cast<void*>(value.data()), data_.data() + pos_, n * sizeof(E));
        pos_ += n * sizeof(E);
      } else {
        const std::size_t n = count(1);  // bounds n: every element here takes >= 1 byte
        value.clear();
        value.resize(n);
        for (auto& e : value) io(e);
      }
    } else {
      static_assert(detail::plain_data<T>, "checkpoint_reader: not plain data and no serialize member");
      need(sizeof(T));
      std::memcpy(static_cast<void*>(&value), data_.data() + pos_, sizeof(T));
      pos_ += sizeof(T);
    }
  }

  /// Overwrites the first n bytes of the plain value at p with the next n bytes, for a record that
  /// an older build wrote shorter (its fields a prefix of today's): the caller sets the rest.
  template <class T>
  void read_bytes(T* p, std::size_t n) {
    static_assert(detail::plain_data<T>, "checkpoint_reader::read_bytes needs plain data");
    if (n > sizeof(T)) fail("holds a record longer than this build's (another format?)");
    need(n);
    std::memcpy(static_cast<void*>(p), data_.data() + pos_, n);
    pos_ += n;
  }

  /// Reads a value and throws, naming `what`, unless it equals `expected` (for fingerprints of
  /// structure: body counts, parameters).
  template <class T>
  void expect(const T& expected, std::string_view what) {
    T stored{};
    io(stored);
    if (std::memcmp(&stored, &expected, sizeof(T)) != 0)
      fail("was written for another run: its " + std::string(what) + " differs from this run's");
  }

  /// Throws unless every payload byte was read.
  void finish() const {
    if (pos_ != end_) fail("has " + std::to_string(end_ - pos_) + " unread payload bytes (another format?)");
  }

  /// Throws input_error naming the file, for serialize() functions that find an inconsistent value.
  [[noreturn]] void fail(const std::string& message) const {
    throw input_error(name_, "checkpoint " + message);
  }

 private:
  void verify(std::string_view fingerprint) {
    if (data_.size() < checkpoint_header_size + 8)
      fail("is truncated (" + std::to_string(data_.size()) + " bytes, less than a header)");
    if (std::memcmp(data_.data(), checkpoint_magic, sizeof checkpoint_magic) != 0)
      fail("is not a cdbcm checkpoint (bad magic)");
    const auto get = [&](std::size_t at, auto& v) { std::memcpy(&v, data_.data() + at, sizeof v); };
    std::uint32_t version = 0;
    std::uint64_t stored_fingerprint = 0, payload = 0, sum = 0;
    get(8, version);
    get(16, stored_fingerprint);
    get(24, payload);
    if (version != checkpoint_format_version)
      fail("has format version " + std::to_string(version) + ", this build reads " +
           std::to_string(checkpoint_format_version));
    if (payload != data_.size() - checkpoint_header_size - 8)
      fail("is truncated or padded: the header announces " + std::to_string(payload) +
           " payload bytes, the file holds " + std::to_string(data_.size() - checkpoint_header_size - 8));
    get(checkpoint_header_size + payload, sum);
    if (fnv1a64(std::string_view(data_.data(), checkpoint_header_size + payload)) != sum)
      fail("is corrupt (checksum mismatch)");
    if (stored_fingerprint != fnv1a64(fingerprint))
      fail("belongs to another run: its configuration fingerprint differs from this run's");
    pos_ = checkpoint_header_size;
    end_ = checkpoint_header_size + payload;
  }

  void need(std::size_t n) const {
    if (n > end_ - pos_) fail("payload ends early (inconsistent contents)");
  }
  // Reads an element count and checks that n * element_size bytes remain.
  std::size_t count(std::size_t element_size) {
    std::uint64_t n = 0;
    io(n);
    if (element_size > 0 && n > (end_ - pos_) / element_size) fail("payload ends early (bad length)");
    return static_cast<std::size_t>(n);
  }

  std::string name_;
  std::string data_;
  std::size_t pos_ = 0, end_ = 0;
};

}  // namespace cdbcm::io
