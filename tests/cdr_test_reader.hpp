#pragma once
// A strict little CDR reader for the tests (not the library's: it shares no code with
// qpath's CdrWriter): checks the CDR_LE encapsulation header, reads each primitive at an offset
// aligned to its size (counted after the header), and fails on reads past the end.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace qpath::test {

class CdrReader {
 public:
  explicit CdrReader(std::string_view bytes) : bytes_(bytes) {
    if (bytes.size() < 4 || bytes.substr(0, 4) != std::string_view("\0\1\0\0", 4)) {
      throw std::runtime_error("CDR: no CDR_LE encapsulation header");
    }
  }
  double f64() { return get<double>(); }
  float f32() { return get<float>(); }
  std::int32_t i32() { return get<std::int32_t>(); }
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::uint8_t u8() { return get<std::uint8_t>(); }
  std::string string() {
    const std::uint32_t n = u32();
    if (n == 0 || at_ + n > bytes_.size() || bytes_[at_ + n - 1] != '\0') {
      throw std::runtime_error("CDR: bad string");
    }
    std::string s(bytes_.substr(at_, n - 1));
    at_ += n;
    return s;
  }
  //! Bytes not read yet.
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  template <class T>
  T get() {
    const std::size_t offset = at_ - 4;
    at_ += (sizeof(T) - offset % sizeof(T)) % sizeof(T);
    if (at_ + sizeof(T) > bytes_.size()) throw std::runtime_error("CDR: read past the end");
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string_view bytes_;
  std::size_t at_ = 4;
};

}  // namespace qpath::test
