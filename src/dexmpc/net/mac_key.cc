#include "dexmpc/net/mac_key.h"

#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <sodium.h>

#include "dexmpc/net/udp_socket.h"

namespace dexmpc::net {
namespace {

static_assert(crypto_auth_BYTES == kMacSize && crypto_auth_KEYBYTES == kMacKeySize);

void InitSodium() {
  static const int ready = sodium_init();  // thread-safe, once; < 0: the library cannot work
  if (ready < 0) throw NetError("libsodium: sodium_init failed");
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return 10 + c - 'a';
  if (c >= 'A' && c <= 'F') return 10 + c - 'A';
  return -1;
}

}  // namespace

MacKey ReadMacKey(const std::string& path) {
  InitSodium();
  struct stat st{};
  if (stat(path.c_str(), &st) != 0) throw NetError(path + ": the key file cannot be read");
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw NetError(path + ": the key file is readable or writable by its group or others (mode " + mode +
                   "): it must be its owner's only (chmod 600 " + path + ")");
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw NetError(path + ": the key file cannot be read");
  std::string digits;
  for (char c : text.str()) {
    if (!std::isspace(static_cast<unsigned char>(c))) digits.push_back(c);
  }
  MacKey key;
  bool hex = digits.size() == 2 * kMacKeySize;
  for (size_t i = 0; hex && i < kMacKeySize; ++i) {
    const int hi = HexDigit(digits[2 * i]), lo = HexDigit(digits[2 * i + 1]);
    hex = hi >= 0 && lo >= 0;
    key.bytes[i] = static_cast<uint8_t>(hi << 4 | lo);
  }
  sodium_memzero(digits.data(), digits.size());
  if (!hex) throw NetError(path + ": the key file must hold the key's 32 bytes as 64 hexadecimal digits");
  return key;
}

void ComputeMac(const MacKey& key, std::span<const uint8_t> message, uint8_t* tag) {
  InitSodium();
  crypto_auth(tag, message.data(), message.size(), key.bytes.data());
}

bool VerifyMac(const MacKey& key, std::span<const uint8_t> message, const uint8_t* tag) {
  InitSodium();
  return crypto_auth_verify(tag, message.data(), message.size(), key.bytes.data()) == 0;
}

}  // namespace dexmpc::net
