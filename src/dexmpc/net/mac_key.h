/// \file
/// The shared key of a set's datagram authentication (docs/protocol.md, "Authentication"): a
/// keyed MAC, libsodium's crypto_auth (HMAC-SHA-512-256, a 32-byte tag), appended to every
/// datagram by Encode and checked by Decode (net/messages.h) when a key is given.
///
/// The key file holds the key's 32 bytes as 64 hexadecimal digits (white space around them is
/// ignored); it must be readable by its owner only (mode 0600 or 0400), since whoever reads it can
/// move the arms.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace dexmpc::net {

inline constexpr size_t kMacKeySize = 32;
inline constexpr size_t kMacSize = 32;

struct MacKey {
  std::array<uint8_t, kMacKeySize> bytes{};
};

/// Reads a key file. Throws NetError naming the file for one that cannot be read, is readable or
/// writable by its group or others, or does not hold exactly 64 hexadecimal digits.
MacKey ReadMacKey(const std::string& path);

/// The MAC of `message` under `key` into tag (kMacSize bytes), and its check (constant time).
void ComputeMac(const MacKey& key, std::span<const uint8_t> message, uint8_t* tag);
bool VerifyMac(const MacKey& key, std::span<const uint8_t> message, const uint8_t* tag);

}  // namespace dexmpc::net
