/// @file number_syntax.cpp
#include "omni_config/number_syntax.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace omni {
namespace config {
namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// Digits from `i`; returns how many.
std::size_t digits(std::string_view t, std::size_t& i) {
  const std::size_t start = i;
  while (i < t.size() && isDigit(t[i])) ++i;
  return i - start;
}

/// true if all of `t` is a decimal number (mantissa with at least one digit,
/// optional exponent with at least one digit).
bool isDecimal(std::string_view t) {
  std::size_t i = 0;
  const std::size_t whole = digits(t, i);
  std::size_t fraction = 0;
  if (i < t.size() && t[i] == '.') {
    ++i;
    fraction = digits(t, i);
  }
  if (whole + fraction == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (digits(t, i) == 0) return false;
  }
  return i == t.size();
}

}  // namespace

std::optional<double> parseNumber(std::string_view text) {
  std::string_view t = text;
  bool negative = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    negative = t[0] == '-';
    t.remove_prefix(1);
  }
  if (t == ".inf" || t == ".Inf" || t == ".INF") {
    const double inf = std::numeric_limits<double>::infinity();
    return negative ? -inf : inf;
  }
  if (!isDecimal(t)) return std::nullopt;
  double v = 0.0;
  // from_chars: locale-independent; fixed|scientific never reads hex, inf or nan.
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) {
    return std::nullopt;  // beyond a double (1e999) or below its smallest (1e-400)
  }
  return negative ? -v : v;
}

std::optional<long long> parseInteger(std::string_view text) {
  std::string_view t = text;
  std::size_t i = 0;
  if (!t.empty() && t[0] == '+') {
    t.remove_prefix(1);  // from_chars takes '-' only
  } else if (!t.empty() && t[0] == '-') {
    i = 1;
  }
  if (digits(t, i) == 0 || i != t.size()) return std::nullopt;
  long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

}  // namespace config
}  // namespace omni
