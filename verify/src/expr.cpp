#include "dualpeg/verify/expr.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

Symbols::Symbols()
    : mu("mu", "\\mu"), l("l"), r("r"), r1("r1", "r_1"), r2("r2", "r_2"), d("d"),
      Sp("Sp", "S_p"), Sh("Sh", "S_h"), k("k"), q("q"), lambda("lambda", "\\lambda"),
      Fx("Fx", "F_x"), Fz("Fz", "F_z"), M("M"), X("X"), Y("Y"), A("A"), B("B"),
      alpha("alpha", "\\alpha"), beta("beta", "\\beta"), gamma("gamma", "\\gamma"),
      zeta("zeta", "\\zeta"), m("m"), c("c") {
  for (int i = 0; i < 4; ++i)
    f[i] = symbol(fmt::format("f{}", i + 1), fmt::format("f_{}", i + 1));
  for (int i = 0; i < 6; ++i) {
    const char c = static_cast<char>('a' + i);
    arm[i] = symbol(fmt::format("r_{}", c), fmt::format("r_{}", c));
  }
  for (const symbol* s : {&mu, &l, &r, &r1, &r2, &d, &Sp, &Sh, &k, &q, &lambda, &Fx, &Fz, &M,
                          &X, &Y, &A, &B, &alpha, &beta, &gamma, &zeta, &m, &c})
    table[s->get_name()] = *s;
  for (const auto& s : f) table[s.get_name()] = s;
  for (const auto& s : arm) table[s.get_name()] = s;
}

const Symbols& symbols() {
  static const Symbols s;
  return s;
}

ex parse_expr(const std::string& text, const std::string& where) {
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw InputError(fmt::format("{}: empty expression", where));
  parser p(symbols().table, true);
  try {
    return p(text);
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (why.find("not found") != std::string::npos)
      why += fmt::format(" (known names: mu l r r1 r2 d Sp Sh k q lambda Fx Fz M X Y A B alpha "
                         "beta gamma zeta m c f1..f4 r_a..r_f)");
    throw InputError(fmt::format("{}: cannot read '{}': {}", where, text, why));
  }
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
  for (const auto& chain : split_top(text, ',')) {
    const auto parts = split_top(chain, '=');
    Equation eq;
    eq.lhs = parse_expr(parts[0], where);
    if (parts.size() == 1) eq.rhs.push_back(0);
    for (std::size_t i = 1; i < parts.size(); ++i) eq.rhs.push_back(parse_expr(parts[i], where));
    eqs.push_back(std::move(eq));
  }
  return eqs;
}

bool is_identically_zero(const ex& e) { return normal(expand(e)).is_zero(); }

ex pretty(const ex& e, const lst& vars) {
  ex n = normal(e);
  lst present;
  for (const auto& v : vars)
    if (n.has(v)) present.append(v);
  if (present.nops() == 0) return n;
  // Collect the numerator over a common denominator only when the expression
  // is polynomial in the variables; a rational dependence stays as it is.
  ex expanded = expand(n);
  for (const auto& v : present)
    if (!expanded.is_polynomial(v)) return n;
  ex out = 0, rest = expanded;
  for (const auto& v : present) {
    const int deg = rest.degree(v);
    for (int p = deg; p >= 1; --p) {
      const ex c = rest.coeff(v, p);
      out += normal(c) * pow(v, p);
      rest = expand(rest - c * pow(v, p));
    }
  }
  return out + normal(rest);
}

std::string to_text(const ex& e) {
  std::ostringstream os;
  os << dflt << e;
  return os.str();
}

std::string to_latex(const ex& e) {
  std::ostringstream os;
  os << latex << e << dflt;
  return os.str();
}

std::string to_text(const Equation& eq) {
  std::string s = to_text(eq.lhs);
  for (const auto& r : eq.rhs) s += " = " + to_text(r);
  return s;
}

std::string to_latex(const Equation& eq) {
  std::string s = to_latex(eq.lhs);
  for (const auto& r : eq.rhs) s += " = " + to_latex(r);
  return s;
}

namespace {

using Fn = std::function<double(const double*)>;

Fn compile(const ex& e, const std::vector<symbol>& vars) {
  if (is_a<numeric>(e)) {
    const numeric& n = ex_to<numeric>(e);
    if (!n.is_real()) throw SolverError("cannot evaluate a complex number: " + to_text(e));
    const double v = n.to_double();
    return [v](const double*) { return v; };
  }
  if (is_a<symbol>(e)) {
    for (std::size_t i = 0; i < vars.size(); ++i)
      if (e.is_equal(vars[i])) return [i](const double* x) { return x[i]; };
    throw SolverError("no value for the symbol " + to_text(e));
  }
  if (is_a<add>(e) || is_a<mul>(e)) {
    std::vector<Fn> ops;
    for (std::size_t i = 0; i < e.nops(); ++i) ops.push_back(compile(e.op(i), vars));
    if (is_a<add>(e))
      return [ops](const double* x) {
        double s = 0;
        for (const auto& f : ops) s += f(x);
        return s;
      };
    return [ops](const double* x) {
      double s = 1;
      for (const auto& f : ops) s *= f(x);
      return s;
    };
  }
  if (is_a<power>(e)) {
    Fn base = compile(e.op(0), vars);
    const ex& expo = e.op(1);
    if (is_a<numeric>(expo) && ex_to<numeric>(expo).is_integer()) {
      const int p = ex_to<numeric>(expo).to_int();
      if (p == -1) return [base](const double* x) { return 1.0 / base(x); };
      if (p == 2) return [base](const double* x) { const double b = base(x); return b * b; };
      return [base, p](const double* x) { return std::pow(base(x), p); };
    }
    Fn ef = compile(expo, vars);
    return [base, ef](const double* x) { return std::pow(base(x), ef(x)); };
  }
  throw SolverError("cannot compile the expression " + to_text(e));
}

}  // namespace

Compiled::Compiled(const ex& e, const std::vector<symbol>& vars) : fn_(compile(e, vars)) {}

}  // namespace dualpeg::verify
