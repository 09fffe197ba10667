/// @file yaml_file.hpp
/// @brief Reading one YAML file: load with structural checks, then typed
///        getters per map ("section") with range checks and unknown-key
///        detection. Every error is a ConfigError "FILE:LINE:COL: key 'a.b' ...".
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni_config/config_error.hpp"
#include "omni_config/range.hpp"

namespace omni {
namespace config {

/// Limits of what load() accepts (the project's files are a few kB, four
/// levels deep).
inline constexpr std::size_t kMaxFileBytes = 1 << 20;
inline constexpr int kMaxNesting = 32;
inline constexpr std::size_t kMaxNodes =
    100000;  ///< also bounds alias ("billion laughs") expansion

/// Where each key of one file was read: dotted key -> position of its value.
class KeyMarks {
 public:
  explicit KeyMarks(std::string file) : file_(std::move(file)) {}
  void record(const std::string& key, const Mark& m) { marks_[key] = m; }
  /// "FILE:LINE:COL" of the key's value, or "FILE" if it was never read.
  std::string where(const std::string& key) const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, Mark> marks_;
};

/// How an out-of-range number is printed in the message: as written in the
/// file, or as the double it reads as (formatNumber: round-trip digits) for a
/// schema that prints values alike whether they came from a file or from code.
enum class Shown { kAsWritten, kAsRead };

/// One map of a YAML file, and the dotted path that leads to it.
class Section {
 public:
  /// Reads and checks `file`: it must be a regular, readable file of at most
  /// kMaxFileBytes, valid YAML, nested at most kMaxNesting deep, every map key
  /// a plain scalar given once, and its top level a map.
  static Section load(const std::string& file);
  /// The same for YAML text (`name` stands for the file in messages).
  static Section parse(const std::string& text, const std::string& name);

  const std::string& file() const { return marks_->file(); }
  const std::string& path() const { return path_; }
  /// Dotted path of a key of this section ("a.b").
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  /// Position of this map, and of the value of `k` (this map's if k is absent).
  Mark mark() const;
  Mark markOf(const std::string& k) const;
  /// Positions of everything read so far in this file (shared by all sections).
  const KeyMarks& marks() const { return *marks_; }

  bool has(const std::string& k) const;
  Section section(const std::string& k);
  std::optional<Section> optionalSection(const std::string& k);
  /// A finite number in `range`.
  double number(const std::string& k, const Range& range = finite(),
                Shown shown = Shown::kAsWritten);
  std::optional<double> optionalNumber(const std::string& k, const Range& range = finite());
  int integer(const std::string& k, int lo, int hi);
  bool boolean(const std::string& k);
  std::string text(const std::string& k);
  /// One of `allowed`.
  std::string choice(const std::string& k, std::initializer_list<const char*> allowed);
  template <std::size_t N>
  std::array<double, N> numbers(const std::string& k, const Range& range = finite(),
                                Shown shown = Shown::kAsWritten) {
    const YAML::Node n = value(k);
    if (!n.IsSequence() || n.size() != N)
      fail(k, "expected a list of " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      out[i] = toNumber(n[i], key(k) + "[" + std::to_string(i) + "]", range, shown);
    }
    return out;
  }
  /// A list of maps with min..max entries; element i is section "k[i]".
  std::vector<Section> list(const std::string& k, std::size_t min, std::size_t max);
  /// A list of min..max texts (scalars).
  std::vector<std::string> texts(const std::string& k, std::size_t min, std::size_t max);
  /// The keys of this map, in the file's order (for maps whose keys are data).
  std::vector<std::string> keys() const;

  /// Throws now for the first key of this map not in `allowed` (before a
  /// missing key is reported, so that a misspelt key is named as such).
  void allowOnly(std::initializer_list<const char*> allowed);
  /// Throws for the first key of this map that was never asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& k, const std::string& what) const;
  /// Runs f(); an std::invalid_argument from omni_core's validation becomes a
  /// ConfigError at this section ("FILE:LINE:COL: key 'path': omni: parameter ...").
  template <class F>
  auto validated(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const std::invalid_argument& e) {
      throw ConfigError(where(file(), mark()) + ": key '" +
                        (path_.empty() ? "(top level)" : path_) + "': " + e.what());
    }
  }

 private:
  Section(const YAML::Node& node, std::string path, std::shared_ptr<KeyMarks> marks);
  YAML::Node get(const std::string& k) const;
  YAML::Node value(const std::string& k);  // required, marks it used
  YAML::Node sequence(const std::string& k, std::size_t min, std::size_t max);  // min..max entries
  double toNumber(const YAML::Node& n, const std::string& full_key, const Range& range,
                  Shown shown = Shown::kAsWritten) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<KeyMarks> marks_;
  std::set<std::string> used_;
};

/// "FILE:LINE:COL: key 'K' = VALUE: allowed RANGE", the one message of an out-of-range value.
std::string rangeMessage(const std::string& at, const std::string& key, const std::string& value,
                         const std::string& allowed);

/// `v` rounded to the nearest int; throws ConfigError "key 'K' = V: ..." if
/// it is not finite or does not fit an int (a silent overflow otherwise).
int toIntChecked(const std::string& key, double v);

}  // namespace config
}  // namespace omni
