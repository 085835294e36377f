/**
 * @file fuzz_common.hpp
 * @brief Helpers shared by the ffrs fuzz targets: a reader that turns fuzz bytes into typed
 *        values, a check that aborts (a "crash" for libFuzzer and for the corpus replay) when an
 *        invariant of the code under test is broken, and a per-process scratch folder for the
 *        targets whose code under test reads files.
 */
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

/// Every fuzz target defines this (the libFuzzer entry point).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

/// Aborts with a message when `cond` is false: the invariant of the code under test is broken.
#define FFRS_FUZZ_CHECK(cond, what)                                                          \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "FFRS_FUZZ_CHECK failed at %s:%d: %s (%s)\n", __FILE__, __LINE__, \
                   #cond, std::string(what).c_str());                                        \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)

namespace ffrs::fuzz {

/// @brief What the code under test made of the last input; the corpus replay checks it against
/// the file name (accept_* must be accepted, reject_* rejected; other names: anything goes).
enum class Outcome { kUnset, kAccepted, kRejected };
inline Outcome& last_outcome() {
  static Outcome o = Outcome::kUnset;
  return o;
}
/// Records the outcome of the current input (true: accepted, planned, converted).
inline void record(bool accepted) {
  last_outcome() = accepted ? Outcome::kAccepted : Outcome::kRejected;
  if (std::getenv("FFRS_FUZZ_VERBOSE"))
    std::fprintf(stderr, "  -> %s\n", accepted ? "accepted" : "rejected");
}

/// @brief Consumes fuzz bytes front to back; once they run out every value reads as zero.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t remaining() const { return size_ - pos_; }

  /// Raw bytes of a trivially copyable value (any bit pattern: NaN, Inf, denormals).
  template <typename T>
  T raw() {
    static_assert(std::is_trivially_copyable_v<T>, "raw() needs a trivially copyable type");
    unsigned char buf[sizeof(T)] = {};
    const std::size_t n = std::min(sizeof(T), remaining());
    if (n > 0) std::memcpy(buf, data_ + pos_, n);
    pos_ += n;
    T v;
    std::memcpy(&v, buf, sizeof(T));
    return v;
  }

  std::uint8_t byte() { return raw<std::uint8_t>(); }
  bool boolean() { return (byte() & 1u) != 0; }

  /// Integer in [lo, hi] (inclusive).
  std::int64_t range(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1u;
    const std::uint64_t r = raw<std::uint64_t>();
    return span == 0 ? static_cast<std::int64_t>(r) : lo + static_cast<std::int64_t>(r % span);
  }

  /// A double that is special (NaN, +-Inf, 0, -0, huge, tiny) with some probability, a raw bit
  /// pattern otherwise, or a "sane" value in [lo, hi].
  double interesting_double(double lo, double hi) {
    switch (byte() % 8) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return (byte() & 1) ? std::numeric_limits<double>::infinity()
                            : -std::numeric_limits<double>::infinity();
      case 2:
        return raw<double>();
      case 3:
        return (byte() & 1) ? 1e300 : -1e-300;
      default:
        return fraction(lo, hi);
    }
  }

  /// A double in [lo, hi] from 16 bits.
  double fraction(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(raw<std::uint16_t>()) / 65535.0;
  }

  /// Up to `max_len` bytes as a string (may contain any byte but NUL).
  std::string string(std::size_t max_len) {
    const std::size_t n =
        std::min<std::size_t>(range(0, static_cast<std::int64_t>(max_len)), remaining());
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    for (char& c : s)
      if (c == '\0') c = ' ';
    return s;
  }

  /// Everything left.
  std::vector<std::uint8_t> rest() {
    std::vector<std::uint8_t> v(data_ + pos_, data_ + size_);
    pos_ = size_;
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// @brief A scratch folder of this process (removed at exit): code that reads only files gets
/// its input through it.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::exists("/dev/shm", ec)
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    auto d = base / ("ffrs_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d, ec);
    static struct Cleanup {
      std::filesystem::path p;
      ~Cleanup() {
        std::error_code e;
        std::filesystem::remove_all(p, e);
      }
    } cleanup{d};
    return d;
  }();
  return dir;
}

/// @brief Writes `size` bytes to `path` (truncating it); aborts if the file cannot be written.
inline void write_file(const std::filesystem::path& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (size > 0) out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  FFRS_FUZZ_CHECK(!out.fail(), "cannot write scratch file " + path.string());
}

}  // namespace ffrs::fuzz
