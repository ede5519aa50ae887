#pragma once
// An output file written under a temporary name in the same directory and renamed into place
// only by commit(): a crash, an error or Ctrl-C never leaves a half-written file under the real
// name. The temporary file is removed by the destructor, and by SIGINT/SIGTERM/SIGHUP.
#include <string>

namespace vdrum::media {

class AtomicOutput {
 public:
  // Creates the temporary file (so an unwritable path fails here, before any work). Throws
  // std::runtime_error with a one-line message.
  explicit AtomicOutput(const std::string& final_path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  void commit();

 private:
  std::string final_, temp_;
  int slot_ = -1;
  bool committed_ = false;
};

// True once SIGINT, SIGTERM or SIGHUP arrived (long loops check it and stop cleanly).
bool interrupted();

}  // namespace vdrum::media
