#include "dualpeg/parse.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <limits>
#include <string>

namespace dualpeg {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// True when text matches the decimal grammar of parse.hpp (not "inf").
bool decimal_grammar(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

}  // namespace

Number read_number(std::string_view text) {
  if (text == "inf" || text == "+inf") return {NumberStatus::Ok, std::numeric_limits<double>::infinity()};
  if (text == "-inf") return {NumberStatus::Ok, -std::numeric_limits<double>::infinity()};
  if (!decimal_grammar(text)) return {NumberStatus::Malformed, 0};
  // from_chars takes no leading '+'.
  std::string_view body = text.front() == '+' ? text.substr(1) : text;
  double v = 0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod says which (it returns ±HUGE_VAL or a tiny value).
    const std::string s(body);
    const double approx = std::strtod(s.c_str(), nullptr);
    return {std::isinf(approx) ? NumberStatus::Overflow : NumberStatus::Underflow, 0};
  }
  if (ec != std::errc() || end != body.data() + body.size()) return {NumberStatus::Malformed, 0};
  if (v != 0 && std::abs(v) < std::numeric_limits<double>::min()) return {NumberStatus::Underflow, 0};
  return {NumberStatus::Ok, v};
}

std::optional<double> parse_double(std::string_view text) {
  const Number n = read_number(text);
  if (n.status != NumberStatus::Ok || !std::isfinite(n.value)) return std::nullopt;
  return n.value;
}

std::string_view number_problem(NumberStatus s) {
  switch (s) {
    case NumberStatus::Ok: return "is a number";
    case NumberStatus::Malformed: return "must be a number";
    case NumberStatus::Overflow: return "is too large for a double (magnitude above 1.8e308)";
    case NumberStatus::Underflow:
      return "is too small for a double (non-zero magnitude below 2.2e-308)";
  }
  return "must be a number";
}

std::string echo(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0, i = 0;
  for (; i < text.size() && shown < max_chars; ++i, ++shown) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  // Do not cut inside a UTF-8 sequence: finish the character.
  while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) out += text[i++];
  if (i < text.size()) out += fmt::format("…({} bytes)", text.size());
  return out;
}

}  // namespace dualpeg
