#include "sage_core/data/byte_codec.h"

#include <cstring>

#include "sage_core/data/data_error.h"

namespace sage {

void ByteWriter::Unsigned(std::uint64_t v, int count) {
  for (int i = 0; i < count; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void ByteWriter::F64(double v) {
  std::uint64_t bits = 0;
  static_assert(sizeof(bits) == sizeof(v));
  std::memcpy(&bits, &v, sizeof(v));
  U64(bits);
}

void ByteWriter::String(std::string_view s) {
  U32(static_cast<std::uint32_t>(s.size()));
  Raw(s);
}

void ByteReader::Need(std::size_t n) const {
  if (remaining() < n) {
    Fail("truncated: needs " + std::to_string(n) + " more bytes at offset " +
         std::to_string(offset_) + ", has " + std::to_string(remaining()));
  }
}

void ByteReader::Fail(const std::string& problem) const { throw DataError(what_ + ": " + problem); }

std::uint64_t ByteReader::Unsigned(int count) {
  Need(static_cast<std::size_t>(count));
  std::uint64_t v = 0;
  for (int i = 0; i < count; ++i) {
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[offset_ + i])) << (8 * i);
  }
  offset_ += static_cast<std::size_t>(count);
  return v;
}

std::uint8_t ByteReader::U8() { return static_cast<std::uint8_t>(Unsigned(1)); }

double ByteReader::F64() {
  const std::uint64_t bits = U64();
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof(v));
  return v;
}

std::string ByteReader::String() {
  const std::uint32_t n = U32();
  return std::string(Raw(n));
}

std::string_view ByteReader::Raw(std::size_t n) {
  Need(n);
  const std::string_view view = bytes_.substr(offset_, n);
  offset_ += n;
  return view;
}

std::uint32_t ByteReader::Count(std::uint32_t limit, const char* name) {
  const std::uint32_t n = U32();
  if (n > limit) {
    Fail(std::string(name) + " count " + std::to_string(n) + " exceeds " + std::to_string(limit));
  }
  return n;
}

}  // namespace sage
