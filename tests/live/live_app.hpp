#pragma once
// Running `vdrum-visualizer live` in tests: start it, learn its pid and OSC port from its ready
// line, read its event log (JSON lines), send it UDP datagrams, sample its memory.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "subprocess.hpp"

namespace live_app {

inline double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Running {
  std::unique_ptr<Subprocess> proc;
  int pid = 0, osc_port = 0;
  std::string jack_port, log_path, ready;
};

// Starts the visualizer with the arguments after `live`; empty ready when it did not come up.
inline Running start(const std::string& log_path, const std::vector<std::string>& args) {
  Running r;
  r.log_path = log_path;
  std::vector<std::string> argv{VDRUM_VISUALIZER, "live", "--headless", "--log-events", log_path};
  argv.insert(argv.end(), args.begin(), args.end());
  r.proc = std::make_unique<Subprocess>(argv);
  r.ready = r.proc->read_line(20.0);
  std::istringstream in(r.ready);
  std::string word;
  while (in >> word) {
    if (word.rfind("pid=", 0) == 0) r.pid = std::stoi(word.substr(4));
    if (word.rfind("osc_port=", 0) == 0) r.osc_port = std::stoi(word.substr(9));
    if (word.rfind("jack_port=", 0) == 0) r.jack_port = word.substr(10);
  }
  return r;
}

inline std::vector<nlohmann::json> read_log(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line, nullptr, false));
  return out;
}

// Waits until the log holds a note line satisfying pred; returns it (or null after timeout_s).
template <class Pred>
nlohmann::json wait_for_note(const std::string& path, Pred pred, double timeout_s) {
  const double end = steady_s() + timeout_s;
  while (steady_s() < end) {
    for (const auto& j : read_log(path))
      if (j.is_object() && j.value("type", "") == "note" && pred(j)) return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return nullptr;
}

inline nlohmann::json summary_of(const std::vector<nlohmann::json>& log) {
  for (auto it = log.rbegin(); it != log.rend(); ++it)
    if (it->is_object() && it->value("type", "") == "summary") return *it;
  return nullptr;
}

class UdpSender {
 public:
  explicit UdpSender(int port) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    to_.sin_family = AF_INET;
    to_.sin_port = htons(uint16_t(port));
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~UdpSender() { close(fd_); }
  bool send(const std::vector<uint8_t>& b) const {
    return sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_) == ssize_t(b.size());
  }

 private:
  int fd_;
  sockaddr_in to_{};
};

// Resident memory of a process, from /proc (kB; 0 if gone).
inline long rss_kb(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long value = 0;
  while (f >> key) {
    if (key == "VmRSS:") {
      f >> value;
      return value;
    }
    f.ignore(4096, '\n');
  }
  return 0;
}

}  // namespace live_app
