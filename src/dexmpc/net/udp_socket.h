/// \file
/// A UDP socket on standalone Asio (Debian's libasio-dev), for the processes' datagrams: bound to
/// one address, sending to others, receiving without blocking or with a bounded wait. After
/// construction it allocates nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

namespace dexmpc::net {

struct Address {
  std::string host = "127.0.0.1";  ///< numeric IPv4 or IPv6, or a host name (resolved to IPv4 first)
  uint16_t port = 0;               ///< 0 when binding: any free port

  std::string ToString() const { return host + ":" + std::to_string(port); }
};

/// A socket that cannot be opened, bound or addressed; what() names the address and the cause.
class NetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class UdpSocket {
 public:
  /// Binds to `local`. Throws NetError for an address that does not parse or resolve, or a port in
  /// use.
  explicit UdpSocket(const Address& local);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  uint16_t port() const;  ///< the bound port (the one chosen when local.port was 0)

  /// A destination, parsed (or resolved) once: SendTo with it does not parse again. Throws NetError.
  class Destination;
  Destination Resolve(const Address& to) const;

  /// Sends one datagram; false when the system refused it (e.g. no buffer space).
  bool SendTo(const Destination& to, std::span<const uint8_t> datagram);

  /// Takes one waiting datagram into buffer and returns its size; 0 when none is waiting. A
  /// datagram larger than the buffer is truncated (and then fails its decoding). Its source's
  /// address goes into *from when given (no allocation: *from's storage is reused).
  size_t Receive(std::span<uint8_t> buffer, Destination* from = nullptr);

  /// Waits up to timeout_s for a datagram; true when one is waiting.
  bool WaitReadable(double timeout_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class UdpSocket::Destination {
 public:
  Destination();
  ~Destination();
  Destination(const Destination&);
  Destination& operator=(const Destination&);
  /// The same address and port.
  bool operator==(const Destination& other) const;
  std::string ToString() const;

 private:
  friend class UdpSocket;
  struct Endpoint;
  std::unique_ptr<Endpoint> endpoint_;
};

}  // namespace dexmpc::net
