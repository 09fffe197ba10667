/// @file args.hpp
/// @brief The one command-line parser of the project's programs (the `omni`
///        subcommands and the microcontroller emulator): --flag, --key VALUE,
///        --key=VALUE, positional arguments (numbers such as -0.2 count as
///        positional). Errors throw UsageError, which the programs turn into
///        exit code 2. Namespace omni::cli: the names the `omni` commands were
///        written with (and forward-declare); the emulator uses the same ones.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni_config/number_syntax.hpp"

namespace omni {
namespace cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  /// flags: options without a value; options: with a value.
  Args(int argc, char** argv, int first, const std::set<std::string>& flags,
       const std::set<std::string>& options) {
    for (int i = first; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--version") {  // every program's, as --help (help_text.hpp)
        flags_.insert("version");
      } else if (a.size() > 2 && a.rfind("--", 0) == 0) {
        std::string key = a.substr(2), value;
        const auto eq = key.find('=');
        const bool inline_value = eq != std::string::npos;
        if (inline_value) {
          value = key.substr(eq + 1);
          key = key.substr(0, eq);
        }
        if (flags.count(key)) {
          if (inline_value) throw UsageError("option --" + key + " takes no value");
          flags_.insert(key);
        } else if (options.count(key)) {
          if (!inline_value) {
            if (i + 1 >= argc) throw UsageError("option --" + key + " needs a value");
            value = argv[++i];
          }
          values_[key] = value;
        } else {
          throw UsageError("unknown option " + a);
        }
      } else if (a == "-h") {
        flags_.insert("help");
      } else {
        positional_.push_back(a);
      }
    }
  }

  bool flag(const std::string& k) const { return flags_.count(k) > 0; }
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  std::string value(const std::string& k, const std::string& def) const {
    const auto it = values_.find(k);
    return it == values_.end() ? def : it->second;
  }
  const std::vector<std::string>& positional() const { return positional_; }

  /// A finite number in the syntax of number_syntax.hpp (decimal: no hex,
  /// inf or nan), as YAML files spell it.
  static double number(const std::string& what, const std::string& text) {
    const std::optional<double> v = config::parseNumber(text);
    if (!v) {
      throw UsageError(what + ": expected a decimal number (such as -0.25 or 1e3), got '" + text +
                       "'");
    }
    if (!std::isfinite(*v)) {
      throw UsageError(what + ": expected a finite number, got '" + text + "'");
    }
    return *v;
  }

  /// A finite number in [min, max].
  static double numberIn(const std::string& what, const std::string& text, double min, double max) {
    const double v = number(what, text);
    if (v < min || v > max) {
      char range[64];
      std::snprintf(range, sizeof range, "[%g, %g]", min, max);
      throw UsageError(what + ": expected a number in " + range + ", got '" + text + "'");
    }
    return v;
  }

  /// A whole number in [min, max] (max at most 2^63 - 1), decimal digits only.
  static std::uint64_t count(const std::string& what, const std::string& text, std::uint64_t min,
                             std::uint64_t max) {
    const std::optional<long long> v = config::parseInteger(text);
    if (!v || *v < 0 || static_cast<std::uint64_t>(*v) < min ||
        static_cast<std::uint64_t>(*v) > max) {
      throw UsageError(what + ": expected a whole number in [" + std::to_string(min) + ", " +
                       std::to_string(max) + "], got '" + text + "'");
    }
    return static_cast<std::uint64_t>(*v);
  }

 private:
  std::set<std::string> flags_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace cli
}  // namespace omni
