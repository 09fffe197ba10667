/// @file yaml_file.cpp
#include "omni_config/yaml_file.hpp"

#include <yaml-cpp/depthguard.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "omni_config/number_syntax.hpp"

namespace omni {
namespace config {

std::string where(const std::string& file, const Mark& mark) {
  if (mark.line <= 0) return file;
  return file + ":" + std::to_string(mark.line) + ":" + std::to_string(mark.column);
}

std::string KeyMarks::where(const std::string& key) const {
  const auto it = marks_.find(key);
  return it == marks_.end() ? file_ : config::where(file_, it->second);
}

std::string rangeMessage(const std::string& at, const std::string& key, const std::string& value,
                         const std::string& allowed) {
  return at + ": key '" + key + "' = " + value + ": allowed " + allowed;
}

int toIntChecked(const std::string& key, double v) {
  const double r = std::round(v);
  if (!(r >= static_cast<double>(INT_MIN) && r <= static_cast<double>(INT_MAX))) {
    std::ostringstream s;
    s << "key '" << key << "' = " << v << ": does not fit an int (allowed [" << INT_MIN << ", "
      << INT_MAX << "])";
    throw ConfigError(s.str());
  }
  return static_cast<int>(r);
}

namespace {

Mark markOfNode(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

/// Structural checks over the whole tree: depth, node count, key types, duplicates.
class TreeCheck {
 public:
  explicit TreeCheck(const std::string& file) : file_(file) {}

  void visit(const YAML::Node& n, const std::string& path, int depth) {
    if (++nodes_ > kMaxNodes) {
      throw ConfigError(where(file_, markOfNode(n)) + ": more than " + std::to_string(kMaxNodes) +
                        " values (aliases expanding?); not a configuration file");
    }
    if (depth > kMaxNesting) {
      throw ConfigError(where(file_, markOfNode(n)) + ": nested deeper than " +
                        std::to_string(kMaxNesting) + " levels at '" + path + "'");
    }
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) {
        visit(n[i], path + "[" + std::to_string(i) + "]", depth + 1);
      }
    } else if (n.IsMap()) {
      std::map<std::string, Mark> seen;
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) {
          throw ConfigError(where(file_, markOfNode(kv.first)) + ": key " + describe(kv.first) +
                            " in '" + (path.empty() ? "(top level)" : path) +
                            "': expected a plain name as key");
        }
        const std::string k = kv.first.Scalar();
        std::string full = path;
        if (!full.empty()) full += '.';
        full += k;
        const Mark m = markOfNode(kv.first);
        const auto [it, inserted] = seen.emplace(k, m);
        if (!inserted) {
          throw ConfigError(where(file_, m) + ": key '" + full + "': given twice (first at line " +
                            std::to_string(it->second.line) + "); remove one");
        }
        visit(kv.second, full, depth + 1);
      }
    }
  }

 private:
  const std::string& file_;
  std::size_t nodes_ = 0;
};

}  // namespace

Section Section::parse(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ConfigError(where(name, {e.mark.line + 1, e.mark.column + 1}) + ": nested too deeply");
  } catch (const YAML::Exception& e) {
    const Mark m = e.mark.line >= 0 ? Mark{e.mark.line + 1, e.mark.column + 1} : Mark{1, 1};
    throw ConfigError(where(name, m) + ": YAML syntax error: " + e.msg);
  }
  TreeCheck(name).visit(root, "", 0);
  if (!root.IsMap()) {
    throw ConfigError(where(name, markOfNode(root).line > 0 ? markOfNode(root) : Mark{1, 1}) +
                      ": expected a map of keys at the top level, got " + describe(root));
  }
  return Section(root, "", std::make_shared<KeyMarks>(name));
}

Section Section::load(const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (ec || !fs::exists(st)) {
    throw ConfigError(file + ": cannot open the file: " +
                      (ec ? ec.message() : std::string("No such file or directory")));
  }
  if (fs::is_directory(st)) throw ConfigError(file + ": is a directory, expected a YAML file");
  if (!fs::is_regular_file(st))
    throw ConfigError(file + ": not a regular file, expected a YAML file");
  const auto size = fs::file_size(file, ec);
  if (!ec && size > kMaxFileBytes) {
    throw ConfigError(file + ": " + std::to_string(size) +
                      " bytes; a configuration file has at most " + std::to_string(kMaxFileBytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot open the file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(file + ": cannot read the file");
  return parse(text.str(), file);
}

Section::Section(const YAML::Node& node, std::string path, std::shared_ptr<KeyMarks> marks)
    : node_(node), path_(std::move(path)), marks_(std::move(marks)) {}

Mark Section::mark() const {
  const Mark m = markOfNode(node_);
  return m.line > 0 ? m : Mark{1, 1};
}

YAML::Node Section::get(const std::string& k) const {
  const YAML::Node& map = node_;  // const operator[]: never inserts
  return map[k];
}

Mark Section::markOf(const std::string& k) const {
  const YAML::Node n = get(k);
  if (n.IsDefined()) {
    const Mark m = markOfNode(n);
    if (m.line > 0) return m;
  }
  return mark();
}

bool Section::has(const std::string& k) const {
  const YAML::Node n = get(k);
  return n.IsDefined() && !n.IsNull();
}

void Section::fail(const std::string& k, const std::string& what) const {
  throw ConfigError(where(file(), markOf(k)) + ": key '" + key(k) + "': " + what);
}

YAML::Node Section::value(const std::string& k) {
  used_.insert(k);
  const YAML::Node n = get(k);
  if (!n.IsDefined() || n.IsNull()) {
    throw ConfigError(where(file(), mark()) + ": key '" + key(k) + "': missing" +
                      (path_.empty() ? std::string() : " in '" + path_ + "'"));
  }
  marks_->record(key(k), markOfNode(n));
  return n;
}

Section Section::section(const std::string& k) {
  const YAML::Node n = value(k);
  if (!n.IsMap()) fail(k, "expected a map, got " + describe(n));
  return Section(n, key(k), marks_);
}

std::optional<Section> Section::optionalSection(const std::string& k) {
  if (!get(k).IsDefined()) {
    used_.insert(k);
    return std::nullopt;
  }
  return section(k);
}

double Section::toNumber(const YAML::Node& n, const std::string& full_key, const Range& range,
                         Shown shown) const {
  const std::string at = where(file(), markOfNode(n).line > 0 ? markOfNode(n) : mark());
  if (!n.IsScalar()) {
    throw ConfigError(at + ": key '" + full_key + "': expected a number in " + range.text() +
                      ", got " + describe(n));
  }
  // One number syntax with the command line (number_syntax.hpp): no hex, no nan.
  const std::optional<double> parsed = parseNumber(n.Scalar());
  if (!parsed) {
    throw ConfigError(at + ": key '" + full_key + "' = '" + n.Scalar() +
                      "': expected a number in " + range.text());
  }
  const double v = *parsed;
  // NaN never lies in a range; inf only in one with an infinite closed end.
  if (!range.contains(v) ||
      (std::isinf(v) && !(v > 0 ? range.hi_kind == Bound::kClosed && std::isinf(range.hi)
                                : range.lo_kind == Bound::kClosed && std::isinf(range.lo)))) {
    throw ConfigError(rangeMessage(
        at, full_key, shown == Shown::kAsWritten ? n.Scalar() : formatNumber(v), range.text()));
  }
  return v;
}

double Section::number(const std::string& k, const Range& range, Shown shown) {
  return toNumber(value(k), key(k), range, shown);
}

std::optional<double> Section::optionalNumber(const std::string& k, const Range& range) {
  if (!get(k).IsDefined()) {
    used_.insert(k);
    return std::nullopt;
  }
  return number(k, range);
}

int Section::integer(const std::string& k, int lo, int hi) {
  const YAML::Node n = value(k);
  const std::string allowed = integersText(lo, hi);
  const std::optional<long long> parsed =
      n.IsScalar() ? parseInteger(n.Scalar()) : std::optional<long long>();
  if (!parsed) {
    throw ConfigError(rangeMessage(where(file(), markOf(k)), key(k),
                                   n.IsScalar() ? "'" + n.Scalar() + "'" : describe(n), allowed));
  }
  const long long v = *parsed;
  if (v < lo || v > hi)
    throw ConfigError(rangeMessage(where(file(), markOf(k)), key(k), n.Scalar(), allowed));
  return static_cast<int>(v);
}

bool Section::boolean(const std::string& k) {
  const YAML::Node n = value(k);
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(k, "expected true or false, got " + describe(n));
  }
}

std::string Section::text(const std::string& k) {
  const YAML::Node n = value(k);
  if (!n.IsScalar()) fail(k, "expected a text, got " + describe(n));
  return n.Scalar();
}

std::string Section::choice(const std::string& k, std::initializer_list<const char*> allowed) {
  std::string v = text(k);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += std::string(list.empty() ? "" : ", ") + a;
  }
  throw ConfigError(
      rangeMessage(where(file(), markOf(k)), key(k), "'" + v + "'", "one of: " + list));
}

YAML::Node Section::sequence(const std::string& k, std::size_t min, std::size_t max) {
  const YAML::Node n = value(k);
  if (!n.IsSequence()) fail(k, "expected a list, got " + describe(n));
  if (n.size() < min || n.size() > max) {
    fail(k, "a list of " + std::to_string(n.size()) + " entries; allowed " +
                (min == max ? std::to_string(min)
                            : std::to_string(min) + " to " + std::to_string(max)));
  }
  return n;
}

std::vector<Section> Section::list(const std::string& k, std::size_t min, std::size_t max) {
  const YAML::Node n = sequence(k, min, max);
  std::vector<Section> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = key(k) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      throw ConfigError(where(file(), markOfNode(n[i]).line > 0 ? markOfNode(n[i]) : markOf(k)) +
                        ": key '" + p + "': expected a map, got " + describe(n[i]));
    }
    out.push_back(Section(n[i], p, marks_));
  }
  return out;
}

std::vector<std::string> Section::texts(const std::string& k, std::size_t min, std::size_t max) {
  const YAML::Node n = sequence(k, min, max);
  std::vector<std::string> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      throw ConfigError(where(file(), markOfNode(n[i]).line > 0 ? markOfNode(n[i]) : markOf(k)) +
                        ": key '" + key(k) + "[" + std::to_string(i) + "]': expected a text, got " +
                        describe(n[i]));
    }
    out.push_back(n[i].Scalar());
  }
  return out;
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

void Section::allowOnly(std::initializer_list<const char*> allowed) {
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    bool ok = false;
    std::string list;
    for (const char* a : allowed) {
      ok = ok || k == a;
      list += std::string(list.empty() ? "" : ", ") + a;
    }
    if (!ok) {
      throw ConfigError(where(file(), markOfNode(kv.first)) + ": key '" + key(k) +
                        "': unknown key (expected one of: " + list + ")");
    }
  }
  for (const char* a : allowed) used_.insert(a);
}

void Section::finish() const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();  // load() made sure keys are scalars
    if (used_.count(k) != 0) continue;
    std::string list;
    for (const std::string& u : used_) list += std::string(list.empty() ? "" : ", ") + u;
    throw ConfigError(where(file(), markOfNode(kv.first)) + ": key '" + key(k) +
                      "': unknown key (expected one of: " + list + ")");
  }
}

}  // namespace config
}  // namespace omni
