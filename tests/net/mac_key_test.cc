// The key file of the datagrams' MAC: read only when it is its owner's alone and holds 64
// hexadecimal digits; errors name the file. Datagrams sealed with a key decode with it alone.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/net/mac_key.h"
#include "dexmpc/net/messages.h"
#include "dexmpc/net/udp_socket.h"

namespace dexmpc::net {
namespace {

const std::string kHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

std::string WriteKey(const std::string& text, mode_t mode) {
  static int n = 0;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("dexmpc_key_" + std::to_string(getpid()) + "_" + std::to_string(n++))).string();
  std::ofstream(path) << text;
  chmod(path.c_str(), mode);
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadMacKey(path);
  } catch (const NetError& e) {
    return e.what();
  }
  return "";
}

TEST(MacKey, AKeyFileOfItsOwnerAloneIsRead) {
  const MacKey key = ReadMacKey(WriteKey(kHex + "\n", 0600));
  for (size_t i = 0; i < kMacKeySize; ++i) EXPECT_EQ(key.bytes[i], i);
  EXPECT_NO_THROW(ReadMacKey(WriteKey(" " + kHex, 0400)));
}

TEST(MacKey, AKeyFileOthersCanReadIsRefusedNamingIt) {
  for (mode_t mode : {0644, 0640, 0604, 0620}) {
    const std::string path = WriteKey(kHex, mode);
    const std::string error = ErrorOf(path);
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find("group or others"), std::string::npos) << error;
    EXPECT_NE(error.find("chmod 600"), std::string::npos) << error;
  }
  EXPECT_NE(ErrorOf(WriteKey(kHex.substr(2), 0600)).find("64 hexadecimal digits"), std::string::npos);
  EXPECT_NE(ErrorOf(WriteKey(kHex.substr(2) + "zz", 0600)).find("64 hexadecimal digits"), std::string::npos);
  EXPECT_NE(ErrorOf("/nonexistent/dexmpc.key").find("/nonexistent/dexmpc.key: the key file cannot be read"),
            std::string::npos);
}

// The MAC is a trailer of kMacSize bytes: the datagram decodes with its key, to the same message,
// and with no other.
TEST(MacKey, ASealedDatagramDecodesWithItsKeyAlone) {
  MacKey key, other;
  key.bytes.fill(7);
  other.bytes.fill(8);
  Header h;
  h.sender = 2;
  h.sequence = 9;
  h.timestamp = 1.5;
  const MotorCommand command{.arm = 3, .time = 1.5, .torque = {0.1, -0.2, 0.3}};
  std::vector<uint8_t> plain(kMaxDatagramSize), sealed(kMaxDatagramSize);
  plain.resize(Encode(h, command, plain));
  sealed.resize(Encode(h, command, sealed, &key));
  ASSERT_EQ(sealed.size(), plain.size() + kMacSize);
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), sealed.begin()));  // the trailer follows the plain datagram
  Header got;
  Payload p;
  ASSERT_EQ(Decode(sealed, &got, &p, &key), DecodeStatus::kOk);
  EXPECT_EQ(std::get<MotorCommand>(p).torque[1], -0.2);
  EXPECT_EQ(Decode(sealed, &got, &p, &other), DecodeStatus::kBadMac);
  EXPECT_EQ(Decode(plain, &got, &p, &key), DecodeStatus::kBadMac);  // no MAC
  EXPECT_EQ(Decode(sealed, &got, &p), DecodeStatus::kBadLength);    // a keyless receiver
  // the largest datagram has room for its MAC
  PolicySetpoints full;
  full.knots = kMaxPolicyKnots;
  full.knot_dt = 0.01;
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  EXPECT_EQ(Encode(h, full, buffer, &key), kMaxDatagramSize);
}

}  // namespace
}  // namespace dexmpc::net
