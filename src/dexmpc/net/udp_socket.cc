#include "dexmpc/net/udp_socket.h"

#include <poll.h>

#include <algorithm>
#include <cmath>

#include <asio.hpp>

namespace dexmpc::net {

struct UdpSocket::Impl {
  asio::io_context io;
  asio::ip::udp::socket socket{io};
};

struct UdpSocket::Destination::Endpoint {
  asio::ip::udp::endpoint value;
};

UdpSocket::Destination::Destination() : endpoint_(std::make_unique<Endpoint>()) {}
UdpSocket::Destination::~Destination() = default;
UdpSocket::Destination::Destination(const Destination& other)
    : endpoint_(std::make_unique<Endpoint>(*other.endpoint_)) {}
UdpSocket::Destination& UdpSocket::Destination::operator=(const Destination& other) {
  *endpoint_ = *other.endpoint_;
  return *this;
}
bool UdpSocket::Destination::operator==(const Destination& other) const {
  return endpoint_->value == other.endpoint_->value;
}
std::string UdpSocket::Destination::ToString() const {
  return endpoint_->value.address().to_string() + ":" + std::to_string(endpoint_->value.port());
}

namespace {

// A numeric address as it is; a host name resolved (at start-up only), its IPv4 address first.
asio::ip::udp::endpoint Parse(const Address& a) {
  asio::error_code error;
  const asio::ip::address address = asio::ip::make_address(a.host, error);
  if (!error) return {address, a.port};
  asio::io_context io;
  asio::ip::udp::resolver resolver(io);
  const auto results = resolver.resolve(a.host, std::to_string(a.port), error);
  if (error || results.empty()) {
    throw NetError(a.ToString() + ": neither a numeric IP address nor a host name that resolves (" +
                   (error ? error.message() : std::string("no address")) + ")");
  }
  for (const auto& r : results) {
    if (r.endpoint().address().is_v4()) return r.endpoint();
  }
  return results.begin()->endpoint();
}

}  // namespace

UdpSocket::UdpSocket(const Address& local) : impl_(std::make_unique<Impl>()) {
  const asio::ip::udp::endpoint endpoint = Parse(local);
  asio::error_code error;
  impl_->socket.open(endpoint.protocol(), error);
  if (!error) impl_->socket.bind(endpoint, error);
  if (!error) impl_->socket.non_blocking(true, error);
  if (error) {
    const std::string why = error == asio::error::address_in_use ? "the port is in use" : error.message();
    throw NetError(local.ToString() + ": cannot bind a UDP socket: " + why);
  }
}

UdpSocket::~UdpSocket() = default;

uint16_t UdpSocket::port() const { return impl_->socket.local_endpoint().port(); }

UdpSocket::Destination UdpSocket::Resolve(const Address& to) const {
  Destination d;
  d.endpoint_->value = Parse(to);
  return d;
}

bool UdpSocket::SendTo(const Destination& to, std::span<const uint8_t> datagram) {
  asio::error_code error;
  impl_->socket.send_to(asio::buffer(datagram.data(), datagram.size()), to.endpoint_->value, 0, error);
  return !error;
}

size_t UdpSocket::Receive(std::span<uint8_t> buffer, Destination* from) {
  asio::error_code error;
  asio::ip::udp::endpoint source;
  const size_t n = impl_->socket.receive_from(asio::buffer(buffer.data(), buffer.size()), source, 0, error);
  if (!error && from) from->endpoint_->value = source;
  // would_block: nothing waiting; other errors (e.g. an ICMP port unreachable reported on Linux
  // for an earlier send) are not datagrams either
  return error ? 0 : n;
}

bool UdpSocket::WaitReadable(double timeout_s) {
  // ppoll: a loop at 1 kHz waits fractions of a millisecond
  pollfd fd{impl_->socket.native_handle(), POLLIN, 0};
  const double t = std::max(0.0, timeout_s);
  timespec timeout{static_cast<time_t>(t), static_cast<long>((t - std::floor(t)) * 1e9)};
  return ::ppoll(&fd, 1, &timeout, nullptr) > 0 && (fd.revents & POLLIN);
}

}  // namespace dexmpc::net
