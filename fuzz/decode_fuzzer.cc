// libFuzzer target for the wire decoder (Debian's clang and libfuzzer-14-dev):
//   cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DDEXMPC_FUZZ=ON
//   ninja -C build/fuzz decode_fuzzer && build/fuzz/decode_fuzzer -runs=1000000
// Each input is tried three times: as it is; sealed (magic, version, length and CRC-32 made
// right, so that the payload decoders see the rest); and sealed with a key's MAC, at a filter of
// an authenticated set (so that the MAC's check and everything after it see it). Decode and the
// receive filters must not crash (ASan and UBSan watch), and whatever decodes must encode back to
// the very same bytes, with the key or without.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "dexmpc/net/mac_key.h"
#include "dexmpc/net/messages.h"
#include "dexmpc/net/receive_filter.h"

#include <zlib.h>

namespace {

using namespace dexmpc::net;

const MacKey& Key() {
  static const MacKey key = [] {
    MacKey k;
    for (size_t i = 0; i < kMacKeySize; ++i) k.bytes[i] = static_cast<uint8_t>(3 * i + 1);
    return k;
  }();
  return key;
}

// The hub's filter of the default set, with the key or without; the datagram's source is the
// sender it names (so that the checks after the address see it).
void Try(std::span<const uint8_t> datagram, const MacKey* key) {
  static ReceiveFilter plain(PeerMap(DefaultDriverArms(4)).hub(), ReceiveRules{});
  static ReceiveFilter keyed = [] {
    ReceiveRules rules;
    rules.key = Key();
    return ReceiveFilter(PeerMap(DefaultDriverArms(4)).hub(), rules);
  }();
  static std::vector<uint8_t> again(kMaxDatagramSize);
  Header header;
  Payload payload;
  if (Decode(datagram, &header, &payload, key) == DecodeStatus::kOk) {
    const size_t n = Encode(header, payload, again, key);
    if (n != datagram.size() || std::memcmp(again.data(), datagram.data(), n) != 0) std::abort();
  }
  const int source = datagram.size() >= kHeaderSize ? datagram[8] : kUnknownSource;
  (key ? keyed : plain).Accept(datagram, source, 1.0, &header, &payload);
}

void Put32(uint8_t* at, uint32_t v) {
  for (int i = 0; i < 4; ++i) at[i] = static_cast<uint8_t>(v >> (8 * i));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Try({data, size}, nullptr);
  Try({data, size}, &Key());
  if (size < kHeaderSize || size + kMacSize > kMaxDatagramSize) return 0;
  static std::vector<uint8_t> sealed(kMaxDatagramSize);
  std::memcpy(sealed.data(), data, size);
  Put32(sealed.data(), kMagic);
  sealed[4] = kProtocolVersion & 0xFF, sealed[5] = kProtocolVersion >> 8;
  Put32(sealed.data() + 24, static_cast<uint32_t>(size - kHeaderSize));
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, sealed.data(), 28);
  crc = crc32(crc, sealed.data() + kHeaderSize, static_cast<uInt>(size - kHeaderSize));
  Put32(sealed.data() + 28, static_cast<uint32_t>(crc));
  Try({sealed.data(), size}, nullptr);
  ComputeMac(Key(), {sealed.data(), size}, sealed.data() + size);
  Try({sealed.data(), size + kMacSize}, &Key());
  return 0;
}
