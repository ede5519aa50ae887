#pragma once
// Reading typed values out of a parsed TOML table, with one-line errors naming the key.
#include <string>
#include <toml++/toml.h>

#include <glm/glm.hpp>

#include "vdrum/animation/kit.hpp"

namespace vdrum::anim::tomlu {

struct Ctx {
  std::string source;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw DataError(source + ": " + key + ": " + what);
  }
};

inline toml::table parse(std::string_view text, const Ctx& c) {
  try {
    return toml::parse(text, c.source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw DataError(c.source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": " +
                    std::string(e.description()));
  }
}

inline bool finite_ok(double v) { return v == v && v < 1e6 && v > -1e6; }

inline double number(const toml::node& n, const Ctx& c, const std::string& key) {
  if (auto v = n.value<double>()) {
    if (!finite_ok(*v)) c.fail(key, "number out of range");
    return *v;
  }
  c.fail(key, "expected a number");
}

inline double number_or(const toml::table& t, std::string_view k, double def, const Ctx& c, const std::string& key) {
  const toml::node* n = t.get(k);
  return n ? number(*n, c, key + "." + std::string(k)) : def;
}

template <int N>
glm::vec<N, float> vec(const toml::node& n, const Ctx& c, const std::string& key) {
  const toml::array* a = n.as_array();
  if (!a || static_cast<int>(a->size()) != N) c.fail(key, "expected an array of " + std::to_string(N) + " numbers");
  glm::vec<N, float> v;
  for (int i = 0; i < N; ++i) v[i] = static_cast<float>(number(*a->get(i), c, key + "[" + std::to_string(i) + "]"));
  return v;
}

template <int N>
glm::vec<N, float> vec_or(const toml::table& t, std::string_view k, glm::vec<N, float> def, const Ctx& c,
                          const std::string& key) {
  const toml::node* n = t.get(k);
  return n ? vec<N>(*n, c, key + "." + std::string(k)) : def;
}

inline const toml::table& table(const toml::node* n, const Ctx& c, const std::string& key) {
  if (!n) c.fail(key, "missing");
  const toml::table* t = n->as_table();
  if (!t) c.fail(key, "expected a table");
  return *t;
}

inline std::string str(const toml::node* n, const Ctx& c, const std::string& key) {
  if (!n) c.fail(key, "missing");
  auto v = n->value<std::string>();
  if (!v) c.fail(key, "expected a string");
  return *v;
}

}  // namespace vdrum::anim::tomlu
