/// @file schema.hpp
/// @brief One schema, two uses. A schema is a function template
///        `keys(K& k, Spec& spec)` that names every key of a file with its
///        allowed range, once; FileKeys runs it over a YAML file (each value
///        is read into the struct and checked as it is read), CodeKeys over a
///        struct built in code (each value is checked). Both throw ConfigError
///        "WHERE: key 'a.b' = VALUE: allowed RANGE", WHERE being FILE:LINE:COL
///        of the value, or the origin the code names.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "omni_config/yaml_file.hpp"
#include "omni_core/validation.hpp"

namespace omni {
namespace config {

/// Reads a file's keys into the struct, each checked as it is read.
class FileKeys {
 public:
  explicit FileKeys(Section section) : s_(std::move(section)) {}

  /// The map `k`: f(its keys); then its keys never asked for are refused.
  template <class F>
  void section(const std::string& k, F&& f) {
    FileKeys sub(s_.section(k));
    f(sub);
    sub.finish();
  }
  /// The map `k` if the file has it: v set and f(its keys, *v); else v empty.
  template <class T, class F>
  void optionalSection(const std::string& k, std::optional<T>& v, F&& f) {
    if (!s_.has(k)) {
      v.reset();
      return;
    }
    v.emplace();
    section(k, [&](FileKeys& sub) { f(sub, *v); });
  }
  /// The list `k` of exactly `n` maps: f(keys of element i, i) for each.
  template <class F>
  void list(const std::string& k, std::size_t n, F&& f) {
    std::vector<Section> items = s_.list(k, n, n);
    for (std::size_t i = 0; i < n; ++i) {
      FileKeys item(std::move(items[i]));
      f(item, i);
      item.finish();
    }
  }
  void number(const std::string& k, double& v, const Range& range) {
    v = s_.number(k, range, Shown::kAsRead);
  }
  template <std::size_t N>
  void numbers(const std::string& k, std::array<double, N>& v, const Range& range) {
    v = s_.numbers<N>(k, range, Shown::kAsRead);
  }
  void integer(const std::string& k, int& v, int lo, int hi) { v = s_.integer(k, lo, hi); }
  /// Refuses the value of `k` (read before; a dotted path below this map) by
  /// a rule beyond its own range, e.g. what the firmware derives from it.
  [[noreturn]] void reject(const std::string& k, const std::string& value,
                           const std::string& allowed) const {
    const std::string full = s_.key(k);
    throw ConfigError(rangeMessage(s_.marks().where(full), full, value, allowed));
  }
  /// Runs omni_core's validation f(); its std::invalid_argument becomes a
  /// ConfigError at this map.
  template <class F>
  void core(F&& f) {
    s_.validated([&] {
      f();
      return 0;
    });
  }
  void finish() const { s_.finish(); }

 private:
  Section s_;
};

/// Checks the keys of a struct built in code; `origin` stands for the file.
class CodeKeys {
 public:
  explicit CodeKeys(std::string origin, std::string path = "")
      : origin_(std::move(origin)), path_(std::move(path)) {}

  template <class F>
  void section(const std::string& k, F&& f) {
    CodeKeys sub(origin_, key(k));
    f(sub);
  }
  template <class T, class F>
  void optionalSection(const std::string& k, std::optional<T>& v, F&& f) {
    if (v) section(k, [&](CodeKeys& sub) { f(sub, *v); });
  }
  template <class F>
  void list(const std::string& k, std::size_t n, F&& f) {
    for (std::size_t i = 0; i < n; ++i) {
      CodeKeys item(origin_, key(k) + "[" + std::to_string(i) + "]");
      f(item, i);
    }
  }
  void number(const std::string& k, const double& v, const Range& range) const {
    if (!range.contains(v)) reject(k, formatNumber(v), range.text());
  }
  template <std::size_t N>
  void numbers(const std::string& k, const std::array<double, N>& v, const Range& range) const {
    for (std::size_t i = 0; i < N; ++i) number(k + "[" + std::to_string(i) + "]", v[i], range);
  }
  void integer(const std::string& k, const int& v, int lo, int hi) const {
    if (v < lo || v > hi) reject(k, std::to_string(v), integersText(lo, hi));
  }
  [[noreturn]] void reject(const std::string& k, const std::string& value,
                           const std::string& allowed) const {
    throw ConfigError(rangeMessage(origin_, key(k), value, allowed));
  }
  template <class F>
  void core(F&& f) const {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin_ + ": key '" + (path_.empty() ? "(top level)" : path_) +
                        "': " + e.what());
    }
  }
  void finish() const {}

 private:
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  std::string origin_;
  std::string path_;
};

}  // namespace config
}  // namespace omni
