// Damaged datagrams for the receivers' fuzz tests: from a list of valid ones, each call gives one
// of six kinds: random bytes of random length (half with the magic), truncated, one bit flipped,
// another protocol version, a wrong checksum, or intact (accepted once, then a duplicate).
// Seeded: the same seed gives the same sequence.
#pragma once

#include <cstring>
#include <random>
#include <vector>

namespace dexmpc::testing {

class BrokenDatagrams {
 public:
  BrokenDatagrams(uint32_t seed, std::vector<std::vector<uint8_t>> valid) : rng_(seed), valid_(std::move(valid)) {}

  const std::vector<uint8_t>& Next() {
    const std::vector<uint8_t>& base = valid_[i_ % valid_.size()];
    switch (kind_(rng_)) {
      case 0:
        d_.resize(std::uniform_int_distribution<size_t>(0, 200)(rng_));
        for (uint8_t& b : d_) b = static_cast<uint8_t>(byte_(rng_));
        if (d_.size() >= 4 && i_ % 2) std::memcpy(d_.data(), "DXMP", 4);
        break;
      case 1:
        d_.assign(base.begin(), base.begin() + std::uniform_int_distribution<size_t>(0, base.size() - 1)(rng_));
        break;
      case 2:
        d_ = base;
        d_[std::uniform_int_distribution<size_t>(0, d_.size() - 1)(rng_)] ^= static_cast<uint8_t>(1 << (i_ % 8));
        break;
      case 3:
        d_ = base;
        d_[4] = static_cast<uint8_t>(2 + i_ % 200);
        break;
      case 4:
        d_ = base;
        d_[28 + i_ % 4] ^= 0x5A;
        break;
      default:
        d_ = base;
        break;
    }
    ++i_;
    return d_;
  }

 private:
  std::mt19937 rng_;
  std::uniform_int_distribution<int> byte_{0, 255}, kind_{0, 5};
  std::vector<std::vector<uint8_t>> valid_;
  std::vector<uint8_t> d_;
  size_t i_ = 0;
};

}  // namespace dexmpc::testing
