#pragma once
// A small CDR (OMG Common Data Representation, XCDR1) encoder for ROS 2 messages: the 4-byte
// encapsulation header for little-endian CDR, then each primitive at an offset that is a multiple
// of its size (counted from after the header), strings as a uint32 length with the terminating
// NUL counted and the NUL, sequences as a uint32 count and their elements, fixed arrays as their
// elements alone. What ROS 2 (rmw Fast DDS and Cyclone DDS) writes and rosbag2 stores.

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace qpath {

static_assert(std::endian::native == std::endian::little, "CdrWriter writes host bytes as CDR_LE");

class CdrWriter {
 public:
  //! Starts a message: the encapsulation header CDR_LE (0x00 0x01) with zero options.
  CdrWriter() { clear(); }
  //! Starts a new message in the same buffer (keeps its capacity).
  void clear() { bytes_.assign({'\0', '\x01', '\0', '\0'}); }

  void u8(std::uint8_t v) { put(v); }
  void i32(std::int32_t v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void u64(std::uint64_t v) { put(v); }
  void f32(float v) { put(v); }
  void f64(double v) { put(v); }
  //! A string: uint32 length including the NUL, the bytes, the NUL.
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.append(s.data(), s.size());
    bytes_.push_back('\0');
  }
  //! The count that starts a sequence; its elements follow.
  void sequence(std::size_t count) { u32(static_cast<std::uint32_t>(count)); }

  //! The message so far (header included).
  const std::string& bytes() const { return bytes_; }

 private:
  // Little-endian on the (x86-64, aarch64) hosts qpath builds for: the bytes as they are in
  // memory, after padding to the value's alignment.
  template <class T>
  void put(T v) {
    static_assert(sizeof(T) <= 8);
    const std::size_t at = bytes_.size() - kHeader;
    bytes_.append((sizeof(T) - at % sizeof(T)) % sizeof(T), '\0');
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    bytes_.append(raw, sizeof(T));
  }
  static constexpr std::size_t kHeader = 4;
  std::string bytes_;
};

}  // namespace qpath
