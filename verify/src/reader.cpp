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

ex parse_expr(const std::string& text, const std::string& where) {
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw InputError(fmt::format("{}: empty expression", where));
  check_reader_limits(text, where, kMaxExpressionLength);
  parser p(symbol_table(), true);
  ex out;
  try {
    out = p(text);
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
      throw InputError(fmt::format("{}: cannot read '{}': numbers must be rationals of at most "
                                   "12 digits",
                                   where, text));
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
