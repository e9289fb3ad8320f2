// The expression reader (GiNaC syntax): limits, one expression, equation
// chains (expr.hpp). The LaTeX reader is latex.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/expr.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

void check_reader_limits(std::string_view text, const std::string& where,
                         std::size_t max_length) {
  const auto shown = [&] {
    return text.size() > 60 ? std::string(text.substr(0, 60)) + "…" : std::string(text);
  };
  if (text.size() > max_length)
    throw InputError(fmt::format("{}: expression of {} characters is longer than the {} a "
                                 "reader accepts: '{}'",
                                 where, text.size(), max_length, shown()));
  int depth = 0, deepest = 0, signs = 0, most_signs = 0, powers = 0;
  for (char c : text) {
    if (c == '(' || c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    if (c == ')' || c == ']' || c == '}') --depth;
    if (c == '^') ++powers;
    if (c == '+' || c == '-') most_signs = std::max(most_signs, ++signs);
    else if (c != ' ' && c != '\t') signs = 0;
  }
  if (deepest > kMaxNesting)
    throw InputError(fmt::format("{}: expression nested {} brackets deep (at most {}): '{}'",
                                 where, deepest, kMaxNesting, shown()));
  if (most_signs > kMaxSignRun)
    throw InputError(fmt::format("{}: {} signs in a row (at most {}): '{}'", where, most_signs,
                                 kMaxSignRun, shown()));
  if (powers > kMaxPowers)
    throw InputError(fmt::format("{}: {} powers '^' in one expression (at most {}): '{}'", where,
                                 powers, kMaxPowers, shown()));
}

namespace {

constexpr const char* kNumberRule =
    "numbers must be integers, fractions or decimals of at most 12 digits above and below the line "
    "(0.5, 1e-3, 7/8)";

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The text with every decimal literal (digits with a point or an exponent:
// 0.5, .25, 1e-3, 2.5E+2) written as the exact fraction it denotes, "(5/10)",
// so that GiNaC reads a rational and never a float. Digits inside a name
// (r1, f12) are not numbers. Mantissas and exponents are bounded first, so a
// hostile "1e999999" is refused before any number is built.
std::string decimals_as_fractions(const std::string& text, const std::string& where) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const bool starts = (std::isdigit(static_cast<unsigned char>(text[i])) ||
                         (text[i] == '.' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1])))) &&
                        (i == 0 || !is_name_char(text[i - 1]));
    if (!starts) {
      out += text[i++];
      continue;
    }
    std::string digits;
    long scale = 0;  // the value is digits · 10^-scale
    bool decimal = false;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) digits += text[i];
    if (i < text.size() && text[i] == '.') {
      decimal = true;
      for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i, ++scale) digits += text[i];
    }
    if (i + 1 < text.size() && (text[i] == 'e' || text[i] == 'E')) {
      std::size_t j = i + 1;
      const bool negative = text[j] == '-';
      if (text[j] == '+' || text[j] == '-') ++j;
      std::string exponent;
      for (; j < text.size() && std::isdigit(static_cast<unsigned char>(text[j])); ++j) exponent += text[j];
      if (!exponent.empty()) {
        decimal = true;
        if (exponent.size() > 3) throw InputError(fmt::format("{}: cannot read '{}': {}", where, text, kNumberRule));
        scale += negative ? std::stol(exponent) : -std::stol(exponent);
        i = j;
      }
    }
    const auto first = digits.find_first_not_of('0');
    digits = first == std::string::npos ? "0" : digits.substr(first);
    if (digits.size() > 24 || scale > 24 || scale < -24)
      throw InputError(fmt::format("{}: cannot read '{}': {}", where, text, kNumberRule));
    if (!decimal) out += digits;
    else if (scale >= 0) out += fmt::format("({}/1{})", digits, std::string(static_cast<std::size_t>(scale), '0'));
    else out += fmt::format("({}{})", digits, std::string(static_cast<std::size_t>(-scale), '0'));
  }
  return out;
}

}  // namespace

ex parse_expr(const std::string& text, const std::string& where) {
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw InputError(fmt::format("{}: empty expression", where));
  check_reader_limits(text, where, kMaxExpressionLength);
  const std::string exact = decimals_as_fractions(text, where);
  parser p(symbol_table(), true);
  ex out;
  try {
    out = p(exact);
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (why.find("not found") != std::string::npos)
      why += " (declare it in the manifest's [[symbol]] list)";
    throw InputError(fmt::format("{}: cannot read '{}': {}", where, text, why));
  }
  // The derivations are rational expressions of modest size; anything else
  // (functions, symbolic or large exponents, huge trees) is refused here rather
  // than left to blow up in expand() or normal().
  std::size_t nodes = 0;
  const auto check = [&](const ex& e, const auto& self) -> void {
    if (++nodes > 5000)
      throw InputError(fmt::format("{}: cannot read '{}': expression too large", where, text));
    // sin and cos of the tilt (the exact kinematics of derivations/states);
    // any other function is refused.
    const bool trig = is_a<function>(e) && (ex_to<function>(e).get_name() == "sin" ||
                                            ex_to<function>(e).get_name() == "cos");
    if (is_a<function>(e) && !trig)
      throw InputError(fmt::format("{}: cannot read '{}': functions such as {}() are not part of "
                                   "the derivation syntax (sin and cos are)",
                                   where, text, ex_to<function>(e).get_name()));
    if (is_a<power>(e)) {
      const ex& p_exp = e.op(1);
      if (!is_a<numeric>(p_exp) || !ex_to<numeric>(p_exp).is_integer() ||
          abs(ex_to<numeric>(p_exp)) > 8)
        throw InputError(fmt::format("{}: cannot read '{}': only integer powers up to 8 are "
                                     "allowed",
                                     where, text));
    }
    if (is_a<numeric>(e) && (!ex_to<numeric>(e).is_rational() ||
                             abs(ex_to<numeric>(e).numer()) > numeric("1000000000000") ||
                             ex_to<numeric>(e).denom() > numeric("1000000000000")))
      throw InputError(fmt::format("{}: cannot read '{}': {}", where, text, kNumberRule));
    if (is_a<symbol>(e) && !in_scope(ex_to<symbol>(e).get_name()))
      throw InputError(fmt::format("{}: cannot read '{}': '{}' is not declared by this folder's "
                                   "manifest (add it to its [[symbol]] list)",
                                   where, text, ex_to<symbol>(e).get_name()));
    for (std::size_t i = 0; i < e.nops(); ++i) self(e.op(i), self);
  };
  check(out, check);
  return out;
}

namespace {

// Splits at `sep` where the bracket depth is 0.
std::vector<std::string> split_top(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  int depth = 0;
  for (char c : s) {
    if (c == '(' || c == '[' || c == '{') ++depth;
    if (c == ')' || c == ']' || c == '}') --depth;
    if (c == sep && depth == 0) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

}  // namespace

std::vector<Equation> parse_equations(const std::string& text, const std::string& where) {
  std::vector<Equation> eqs;
  check_reader_limits(text, where, kMaxEquationLength);
  if (text.find("==") != std::string::npos)
    throw InputError(fmt::format("{}: cannot read '{}': '==' (write one '=' between the sides)",
                                 where, text));
  for (const auto& chain : split_top(text, ',')) {
    const auto parts = split_top(chain, '=');
    if (parts.size() == 1)
      throw InputError(fmt::format("{}: cannot read '{}': expected an equation 'a = b' (a row "
                                   "is written 'expr = 0')",
                                   where, chain));
    Equation eq;
    eq.lhs = parse_expr(parts[0], where);
    for (std::size_t i = 1; i < parts.size(); ++i) eq.rhs.push_back(parse_expr(parts[i], where));
    eqs.push_back(std::move(eq));
  }
  return eqs;
}

}  // namespace dualpeg::verify
