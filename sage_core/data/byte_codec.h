// Little-endian encoding of plain values into a byte string and bounds-checked
// decoding back, independent of the host byte order: the building blocks of the
// binary window cache.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace sage {

class ByteWriter {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void U16(std::uint16_t v) { Unsigned(v, 2); }
  void U32(std::uint32_t v) { Unsigned(v, 4); }
  void U64(std::uint64_t v) { Unsigned(v, 8); }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void F64(double v);
  void Vec2(const Eigen::Vector2d& v) {
    F64(v.x());
    F64(v.y());
  }
  void String(std::string_view s);  // u32 length, then the bytes
  void Raw(std::string_view s) { bytes_.append(s.data(), s.size()); }

  const std::string& bytes() const { return bytes_; }
  std::string Take() { return std::move(bytes_); }
  void Reserve(std::size_t n) { bytes_.reserve(n); }

 private:
  void Unsigned(std::uint64_t v, int count);
  std::string bytes_;
};

// Every read throws DataError("<what>: truncated ...") when fewer bytes remain
// than it needs.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  std::uint8_t U8();
  std::uint16_t U16() { return static_cast<std::uint16_t>(Unsigned(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Unsigned(4)); }
  std::uint64_t U64() { return Unsigned(8); }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }
  double F64();
  Eigen::Vector2d Vec2() {
    const double x = F64();
    return Eigen::Vector2d(x, F64());
  }
  std::string String();
  std::string_view Raw(std::size_t n);
  // A count that must not exceed `limit` (guards allocations against corrupt
  // input).
  std::uint32_t Count(std::uint32_t limit, const char* name);

  std::size_t remaining() const { return bytes_.size() - offset_; }
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  std::uint64_t Unsigned(int count);
  void Need(std::size_t n) const;
  std::string_view bytes_;
  std::size_t offset_ = 0;
  std::string what_;
};

}  // namespace sage
