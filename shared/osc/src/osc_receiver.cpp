#include "vdrum/osc_receiver.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace vdrum::osc {

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

OscNoteReceiver::OscNoteReceiver(const OscReceiverConfig& config) : capacity_(config.queue_capacity) {
  if (config.port < 0 || config.port > 65535) throw std::runtime_error("OSC port must be within 0..65535");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(uint16_t(config.port));
  const std::string listen = config.multicast_group.empty() ? config.listen_address : "0.0.0.0";
  if (inet_pton(AF_INET, listen.c_str(), &addr.sin_addr) != 1)
    throw std::runtime_error("OSC listen address '" + listen + "' is not an IPv4 address");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("OSC: cannot open a UDP socket: ") + std::strerror(errno));
  // Several listeners may share a multicast group's port; a unicast port is ours alone,
  // so a second visualizer on it fails loudly instead of getting half the notes.
  const int one = 1;
  if (!config.multicast_group.empty()) setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const int rcvbuf = 4 << 20;  // floods arrive faster than a frame: let the kernel hold them
  setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string err = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("OSC: cannot listen on " + listen + ":" + std::to_string(config.port) + ": " + err);
  }
  if (!config.multicast_group.empty()) {
    ip_mreq mreq{};
    if (inet_pton(AF_INET, config.multicast_group.c_str(), &mreq.imr_multiaddr) != 1 ||
        inet_pton(AF_INET, config.listen_address.c_str(), &mreq.imr_interface) != 1 ||
        setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
      const std::string err = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("OSC: cannot join multicast group " + config.multicast_group + ": " + err);
    }
  }
  socklen_t len = sizeof addr;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  thread_ = std::thread([this] { run(); });
}

OscNoteReceiver::~OscNoteReceiver() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
}

void OscNoteReceiver::run() {
  std::vector<uint8_t> buf(65536);
  std::vector<OscNote> notes;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(uint32_t))];
  while (!stop_) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    iovec iov{buf.data(), buf.size()};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n < 0) continue;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t total;
        std::memcpy(&total, CMSG_DATA(c), sizeof total);
        kernel_dropped_ = total;  // the kernel's running count for this socket
      }
    }
    const double now = steady_now_s();
    notes.clear();
    OscDecodeStats s;
    decode_osc_packet(buf.data(), size_t(n), notes, s);
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.add(s);
    for (const OscNote& note : notes) {
      if (queue_.size() >= capacity_) {
        ++dropped_;
        continue;
      }
      queue_.push_back({note, now});
    }
  }
}

size_t OscNoteReceiver::drain(std::vector<ReceivedNote>& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  const size_t n = queue_.size();
  out.insert(out.end(), queue_.begin(), queue_.end());
  queue_.clear();
  return n;
}

OscDecodeStats OscNoteReceiver::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace vdrum::osc
