#include "dualpeg/parse.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <limits>
#include <algorithm>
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
  // from_chars (chars_format::general) reads exactly the decimal grammar plus
  // the words inf, infinity and nan, and no leading '+': strip one '+', and
  // refuse the words below (they come out non-finite).
  std::string_view body = !text.empty() && text.front() == '+' ? text.substr(1) : text;
  if (body.empty() || body.front() == '+' || (body.front() == '-' && text.front() == '+'))
    return {NumberStatus::Malformed, 0};
  double v = 0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (ec == std::errc::result_out_of_range) {
    if (!decimal_grammar(text)) return {NumberStatus::Malformed, 0};
    // Overflow or underflow: strtod says which (it returns ±HUGE_VAL or a tiny value).
    const std::string s(body);
    const double approx = std::strtod(s.c_str(), nullptr);
    return {std::isinf(approx) ? NumberStatus::Overflow : NumberStatus::Underflow, 0};
  }
  if (ec != std::errc() || end != body.data() + body.size() || !std::isfinite(v))
    return {NumberStatus::Malformed, 0};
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

namespace {

// The value of a decimal-grammar text when it is a whole number in
// [0, 2^64 - 1] (see parse_whole); nullopt for a fraction, a negative value or
// an overflow.
std::optional<std::uint64_t> exact_whole(std::string_view s) {
  std::size_t i = 0;
  const bool negative = !s.empty() && s[0] == '-';
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) ++i;
  std::string digits;  // the mantissa's digits, the fraction's included
  std::int64_t scale = 0;  // value = digits × 10^scale
  for (; i < s.size() && is_digit(s[i]); ++i) digits += s[i];
  if (i < s.size() && s[i] == '.')
    for (++i; i < s.size() && is_digit(s[i]); ++i) digits += s[i], --scale;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    const bool minus = i < s.size() && s[i] == '-';
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::int64_t e = 0;
    constexpr std::int64_t kCap = std::int64_t{1} << 60;  // saturate: beyond any text's length
    for (; i < s.size(); ++i) e = e > kCap / 10 ? kCap : e * 10 + (s[i] - '0');
    scale += minus ? -e : e;
  }
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size()));
  if (digits.empty()) return 0;  // zero, whatever the sign and exponent
  if (negative) return std::nullopt;
  // A negative scale drops trailing digits, which must be zeros.
  for (; scale < 0; ++scale) {
    if (digits.back() != '0') return std::nullopt;
    digits.pop_back();
  }
  if (scale > 20) return std::nullopt;  // at least 10^20 > 2^64 - 1
  digits.append(static_cast<std::size_t>(scale), '0');
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return v;
}

// "9007199254740992 (2^53)" for the sample cap, the number otherwise.
std::string count_bound(std::uint64_t v) {
  return v == kMaxSamples ? fmt::format("{} (2^53)", v) : fmt::format("{}", v);
}

}  // namespace

InputError whole_range_error(std::string_view what, std::uint64_t lo, std::uint64_t hi,
                             std::string_view got) {
  return InputError(fmt::format("{} must be a whole number from {} to {} (got {})", what,
                                count_bound(lo), count_bound(hi), got));
}

std::uint64_t parse_whole(std::string_view text, std::string_view what, std::uint64_t lo,
                          std::uint64_t hi) {
  const std::string got = fmt::format("'{}'", echo(text));
  if (!decimal_grammar(text)) {
    // "inf" is of the grammar but not whole; anything else is not a number.
    if (read_number(text).status == NumberStatus::Ok) throw whole_range_error(what, lo, hi, got);
    throw InputError(fmt::format("{} {} (got {})", what, number_problem(NumberStatus::Malformed), got));
  }
  const auto v = exact_whole(text);
  if (!v || *v < lo || *v > hi) throw whole_range_error(what, lo, hi, got);
  return *v;
}

void check_samples(std::uint64_t n, std::string_view what, std::uint64_t lo, std::uint64_t hi) {
  hi = std::min(hi, kMaxSamples);
  if (n < lo || n > hi) throw whole_range_error(what, lo, hi, fmt::format("{}", n));
}

std::string echo(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0, i = 0;
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  for (; i < text.size() && shown < max_chars; ++shown) {
    const unsigned char c = byte(i);
    if (c < 0x80) {  // ASCII: C0 controls and DEL escaped
      out += c < 0x20 || c == 0x7f ? fmt::format("\\x{:02x}", c) : std::string(1, static_cast<char>(c));
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence is kept, but the C1 controls U+0080–U+009F
    // (0xC2 0x80–0x9F: CSI, OSC … to a terminal) are escaped; a byte that does
    // not start a well-formed sequence (a lone 0x9B is CSI to an 8-bit
    // terminal) is escaped as itself.
    const std::size_t len = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
    bool ok = len > 0 && i + len <= text.size();
    for (std::size_t k = 1; ok && k < len; ++k) ok = (byte(i + k) & 0xC0) == 0x80;
    if (!ok) {
      out += fmt::format("\\x{:02x}", c);
      ++i;
    } else if (c == 0xC2 && byte(i + 1) < 0xA0) {
      out += fmt::format("\\u{:04x}", byte(i + 1));
      i += 2;
    } else {
      out.append(text.substr(i, len));
      i += len;
    }
  }
  if (i < text.size()) out += fmt::format("…({} bytes)", text.size());
  return out;
}

}  // namespace dualpeg
