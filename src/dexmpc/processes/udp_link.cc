#include "dexmpc/processes/udp_link.h"

#include <algorithm>

#include "dexmpc/net/messages.h"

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

size_t UdpLink::Receive(double now, std::span<uint8_t> buffer) {
  if (!faults_) return socket_.Receive(buffer);
  if (const size_t due = faults_->Pop(now, buffer)) return due;
  for (size_t n; (n = socket_.Receive(scratch_)) > 0;) {
    // the sender id, unchecked (the receiver checks the datagram)
    const int sender = n >= net::kHeaderSize ? scratch_[8] | scratch_[9] << 8 : -1;
    if (std::find(fault_free_.begin(), fault_free_.end(), sender) != fault_free_.end()) {
      const size_t size = std::min(n, buffer.size());
      std::copy_n(scratch_.begin(), size, buffer.begin());
      return size;
    }
    faults_->Push(std::span(scratch_).first(n), now);
    if (const size_t due = faults_->Pop(now, buffer)) return due;
  }
  return 0;
}

void UdpLink::Wait(double timeout_s) {
  // with faults a held datagram may fall due before one arrives: wait no longer than 0.5 ms
  socket_.WaitReadable(faults_ ? std::min(timeout_s, 0.0005) : timeout_s);
}

}  // namespace dexmpc
