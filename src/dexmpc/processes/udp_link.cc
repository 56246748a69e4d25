#include "dexmpc/processes/udp_link.h"

#include <algorithm>

#include "dexmpc/net/messages.h"
#include "dexmpc/net/receive_filter.h"

namespace dexmpc {

UdpLink::UdpLink(const net::Address& local, const std::vector<net::Address>& peers, const net::FaultSettings& faults,
                 std::vector<int> fault_free_senders)
    : socket_(local), fault_free_(std::move(fault_free_senders)), scratch_(net::kMaxDatagramSize) {
  for (const net::Address& a : peers) {
    if (a.port == 0) {
      peers_.emplace_back();
    } else {
      peers_.emplace_back(socket_.Resolve(a));
    }
  }
  if (faults.any()) faults_.emplace(faults);
}

void UdpLink::Send(int peer, std::span<const uint8_t> datagram) {
  if (peer < 0 || peer >= static_cast<int>(peers_.size()) || !peers_[peer]) {
    ++send_failures_;
    return;
  }
  ++sent_;
  send_failures_ += !socket_.SendTo(*peers_[peer], datagram);
}

int UdpLink::PeerOf(const net::UdpSocket::Destination& from) const {
  for (size_t i = 0; i < peers_.size(); ++i) {
    if (peers_[i] && *peers_[i] == from) return static_cast<int>(i);
  }
  return net::kUnknownSource;
}

size_t UdpLink::Receive(double now, std::span<uint8_t> buffer, int* source) {
  if (!faults_) {
    const size_t n = socket_.Receive(buffer, &from_);
    if (n > 0) *source = PeerOf(from_);
    unknown_sources_ += n > 0 && *source == net::kUnknownSource;
    return n;
  }
  if (const size_t due = faults_->Pop(now, buffer, source)) return due;
  for (size_t n; (n = socket_.Receive(scratch_, &from_)) > 0;) {
    const int peer = PeerOf(from_);
    unknown_sources_ += peer == net::kUnknownSource;
    if (std::find(fault_free_.begin(), fault_free_.end(), peer) != fault_free_.end()) {
      const size_t size = std::min(n, buffer.size());
      std::copy_n(scratch_.begin(), size, buffer.begin());
      *source = peer;
      return size;
    }
    faults_->Push(std::span(scratch_).first(n), now, peer);
    if (const size_t due = faults_->Pop(now, buffer, source)) return due;
  }
  return 0;
}

void UdpLink::Wait(double timeout_s) {
  // with faults a held datagram may fall due before one arrives: wait no longer than 0.5 ms
  socket_.WaitReadable(faults_ ? std::min(timeout_s, 0.0005) : timeout_s);
}

}  // namespace dexmpc
