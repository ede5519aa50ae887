#pragma once
// The text files models ship as: read whole, then taken apart as whitespace-separated tokens
// with line numbers for the errors.
#include <string>
#include <string_view>

namespace vdrum::dsp {

// The whole file; throws std::runtime_error("LABEL PATH: what") if it is not a readable regular
// file of at most max_bytes.
std::string read_model_file(const std::string& path, const std::string& label, long long max_bytes);

class ModelTokens {
 public:
  ModelTokens(std::string_view text, const std::string& name) : text_(text), name_(name) {}
  // Throws std::runtime_error("NAME: line N: what").
  [[noreturn]] void fail(const std::string& what) const;
  std::string_view word();
  void expect(std::string_view w);
  // A finite decimal number, whatever the host's locale.
  double number();
  // A number that is finite as a float too (1e300 is a finite double and an infinite float).
  float float_number();
  int integer(int lo, int hi);
  size_t remaining() const { return text_.size() - pos_; }

 private:
  double parse_number(std::string_view w) const;
  std::string_view text_;
  std::string name_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace vdrum::dsp
