#include "vdrum/media/atomic_output.hpp"

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace vdrum::media {
namespace {

// Temporary paths to remove from a signal handler: fixed buffers, no allocation there.
constexpr int kSlots = 8;
std::array<std::array<char, 4096>, kSlots> g_paths{};
std::array<std::atomic<bool>, kSlots> g_used{};
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_handlers{false};

extern "C" void on_signal(int sig) {
  g_interrupted.store(true);
  // A second signal: remove the temporary files and leave at once.
  static std::atomic<int> count{0};
  if (count.fetch_add(1) >= 1) {
    for (int i = 0; i < kSlots; ++i)
      if (g_used[i].load()) unlink(g_paths[i].data());
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

void install_handlers() {
  if (g_handlers.exchange(true)) return;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
}

}  // namespace

bool interrupted() { return g_interrupted.load(); }

AtomicOutput::AtomicOutput(const std::string& final_path) : final_(final_path) {
  namespace fs = std::filesystem;
  const fs::path p(final_path);
  if (p.filename().empty()) throw std::runtime_error(final_path + ": not a file name");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw std::runtime_error(final_path + ": is a directory");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  // Hidden, with the real extension kept (ffmpeg and viewers go by it).
  temp_ = (dir / ("." + p.stem().string() + ".partial-" + std::to_string(getpid()) + p.extension().string())).string();
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(final_path + ": cannot write (" + std::strerror(errno) + ")");
  ::close(fd);
  install_handlers();
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (temp_.size() < g_paths[i].size() && g_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_paths[i].data(), temp_.c_str(), temp_.size() + 1);
      slot_ = i;
      break;
    }
  }
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) ::unlink(temp_.c_str());
  if (slot_ >= 0) g_used[slot_].store(false);
}

void AtomicOutput::commit() {
  if (std::rename(temp_.c_str(), final_.c_str()) != 0)
    throw std::runtime_error(final_ + ": cannot rename the finished file into place (" + std::strerror(errno) + ")");
  committed_ = true;
}

}  // namespace vdrum::media
