#include "vdrum/dsp/model_text.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace vdrum::dsp {

std::string read_model_file(const std::string& path, const std::string& label, long long max_bytes) {
  const std::string name = label + " " + path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(name + ": cannot open (not a file)");
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw std::runtime_error(name + ": cannot open");
  const std::streamoff size = f.tellg();
  if (size < 0) throw std::runtime_error(name + ": cannot read");
  if (size > max_bytes) throw std::runtime_error(name + ": larger than " + std::to_string(max_bytes >> 20) + " MB");
  std::string text(size_t(size), '\0');
  f.seekg(0);
  if (!f.read(text.data(), size)) throw std::runtime_error(name + ": cannot read");
  return text;
}

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
}  // namespace

void ModelTokens::fail(const std::string& what) const {
  throw std::runtime_error(name_ + ": line " + std::to_string(line_) + ": " + what);
}

std::string_view ModelTokens::word() {
  while (pos_ < text_.size() && is_space(text_[pos_])) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  if (pos_ >= text_.size()) fail("unexpected end of file");
  const size_t start = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  return text_.substr(start, pos_ - start);
}

void ModelTokens::expect(std::string_view w) {
  const auto got = word();
  if (got != w) fail("expected '" + std::string(w) + "', got '" + std::string(got) + "'");
}

// from_chars, not strtod: the host's locale (a decimal comma) must not change what a model file
// says, and a model holds some 100000 numbers.
double ModelTokens::number() { return parse_number(word()); }

double ModelTokens::parse_number(std::string_view w) const {
  const char* first = w.data() + (w.front() == '+' ? 1 : 0);  // strtod took a leading plus
  double v = 0.0;
  const auto [end, ec] = std::from_chars(first, w.data() + w.size(), v);
  if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(v)) fail("not a finite number: '" + std::string(w) + "'");
  return v;
}

float ModelTokens::float_number() {
  const std::string_view w = word();
  const double v = parse_number(w);
  if (!std::isfinite(float(v))) fail("not a finite float: '" + std::string(w) + "'");
  return float(v);
}

int ModelTokens::integer(int lo, int hi) {
  const double v = number();
  if (v != std::floor(v) || v < lo || v > hi) fail("expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  return int(v);
}

}  // namespace vdrum::dsp
