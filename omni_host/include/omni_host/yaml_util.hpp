/// @file yaml_util.hpp
/// @brief Small yaml-cpp helpers whose errors read "FILE:LINE:COL: key 'a.b': what was expected".
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace omni {
namespace host {

/// Error in a YAML file, with position.
class YamlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline std::string yamlWhere(const std::string& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

[[noreturn]] inline void yamlFail(const std::string& file, const YAML::Node& node,
                                  const std::string& key, const std::string& what) {
  throw YamlError(yamlWhere(file, node) + ": key '" + key + "': " + what);
}

/// Loads a file; syntax errors become "FILE:LINE:COL: message".
inline YAML::Node yamlLoadFile(const std::string& file) {
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw YamlError(file + ": cannot open the file");
  } catch (const YAML::ParserException& e) {
    throw YamlError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                    std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

/// The child `key` of map `parent` (path `prefix`), which must exist.
inline YAML::Node yamlChild(const std::string& file, const YAML::Node& parent,
                            const std::string& prefix, const std::string& key) {
  const std::string path = prefix.empty() ? key : prefix + "." + key;
  if (!parent.IsMap()) yamlFail(file, parent, prefix.empty() ? "(top level)" : prefix, "expected a map");
  const YAML::Node child = parent[key];
  if (!child.IsDefined() || child.IsNull()) yamlFail(file, parent, path, "missing");
  return child;
}

/// Rejects keys of `map` not in `allowed` (catches typos).
inline void yamlOnlyKeys(const std::string& file, const YAML::Node& map, const std::string& prefix,
                         std::initializer_list<const char*> allowed) {
  if (!map.IsMap()) yamlFail(file, map, prefix.empty() ? "(top level)" : prefix, "expected a map");
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      yamlFail(file, kv.first, prefix.empty() ? k : prefix + "." + k,
               "unknown key (expected one of: " + list + ")");
    }
  }
}

/// A finite number (".inf" accepted only if allow_inf); `path` names it in errors.
inline double yamlNumberAt(const std::string& file, const YAML::Node& node, const std::string& path,
                           bool allow_inf = false) {
  double v = 0.0;
  if (!node.IsScalar()) yamlFail(file, node, path, "expected a number");
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    yamlFail(file, node, path, "expected a number, got '" + node.Scalar() + "'");
  }
  if (std::isnan(v) || (std::isinf(v) && !allow_inf)) yamlFail(file, node, path, "expected a finite number");
  return v;
}

inline double yamlNumber(const std::string& file, const YAML::Node& parent, const std::string& prefix,
                         const std::string& key, bool allow_inf = false) {
  return yamlNumberAt(file, yamlChild(file, parent, prefix, key),
                      prefix.empty() ? key : prefix + "." + key, allow_inf);
}

inline bool yamlBool(const std::string& file, const YAML::Node& parent, const std::string& prefix,
                     const std::string& key) {
  const YAML::Node n = yamlChild(file, parent, prefix, key);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    yamlFail(file, n, prefix + "." + key, "expected true or false, got '" + n.Scalar() + "'");
  }
}

inline int yamlInt(const std::string& file, const YAML::Node& parent, const std::string& prefix,
                   const std::string& key) {
  const YAML::Node n = yamlChild(file, parent, prefix, key);
  try {
    return n.as<int>();
  } catch (const YAML::Exception&) {
    yamlFail(file, n, prefix + "." + key, "expected an integer, got '" + n.Scalar() + "'");
  }
}

/// Runs `f`; an std::invalid_argument from omni_core validation becomes a
/// YamlError pointing at `node`.
template <class F>
auto yamlValidated(const std::string& file, const YAML::Node& node, const std::string& key, F&& f)
    -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    yamlFail(file, node, key, e.what());
  }
}

}  // namespace host
}  // namespace omni
