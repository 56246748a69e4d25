/// \file
/// Little-endian byte writing and reading for the wire protocol (docs/protocol.md): every field is
/// written at its offset, byte by byte, so the layout does not depend on the host's endianness,
/// its struct padding or its alignment. Neither class allocates.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace dexmpc::net {

/// Writes fields one after the other into a caller's buffer. Writing past its end sets overflow()
/// and writes nothing more.
class ByteWriter {
 public:
  explicit ByteWriter(std::span<uint8_t> buffer) : buffer_(buffer) {}

  void U8(uint8_t v) { Bytes(&v, 1); }
  void U16(uint16_t v) { Unsigned(v, 2); }
  void U32(uint32_t v) { Unsigned(v, 4); }
  void I32(int32_t v) { Unsigned(static_cast<uint32_t>(v), 4); }
  void U64(uint64_t v) { Unsigned(v, 8); }
  void F64(double v) { U64(std::bit_cast<uint64_t>(v)); }
  void Zeros(size_t n) {
    for (size_t i = 0; i < n; ++i) U8(0);
  }
  void Bytes(const void* data, size_t n) {
    if (overflow_ || n > buffer_.size() - size_) {
      overflow_ = true;
      return;
    }
    std::memcpy(buffer_.data() + size_, data, n);
    size_ += n;
  }

  size_t size() const { return size_; }
  bool overflow() const { return overflow_; }
  uint8_t* data() { return buffer_.data(); }

 private:
  void Unsigned(uint64_t v, int bytes) {
    uint8_t b[8];
    for (int i = 0; i < bytes; ++i) b[i] = static_cast<uint8_t>(v >> (8 * i));
    Bytes(b, bytes);
  }
  std::span<uint8_t> buffer_;
  size_t size_ = 0;
  bool overflow_ = false;
};

/// Reads fields one after the other. Reading past the end sets underflow() and gives zeros.
class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> data) : data_(data) {}

  uint8_t U8() { return static_cast<uint8_t>(Unsigned(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Unsigned(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Unsigned(4)); }
  int32_t I32() { return static_cast<int32_t>(U32()); }
  uint64_t U64() { return Unsigned(8); }
  double F64() { return std::bit_cast<double>(U64()); }
  void Skip(size_t n) {
    if (n > remaining()) {
      underflow_ = true;
      position_ = data_.size();
      return;
    }
    position_ += n;
  }

  size_t position() const { return position_; }
  size_t remaining() const { return data_.size() - position_; }
  bool underflow() const { return underflow_; }

 private:
  uint64_t Unsigned(int bytes) {
    if (static_cast<size_t>(bytes) > remaining()) {
      underflow_ = true;
      position_ = data_.size();
      return 0;
    }
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(data_[position_ + i]) << (8 * i);
    position_ += bytes;
    return v;
  }
  std::span<const uint8_t> data_;
  size_t position_ = 0;
  bool underflow_ = false;
};

}  // namespace dexmpc::net
