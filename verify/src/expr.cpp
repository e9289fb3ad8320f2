#include "dualpeg/verify/expr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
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
    const char letter = static_cast<char>('a' + i);
    arm[i] = symbol(fmt::format("r_{}", letter), fmt::format("r_{}", letter));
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

namespace {
GiNaC::symtab& mutable_table() {
  static GiNaC::symtab t = symbols().table;
  return t;
}
}  // namespace

const GiNaC::symtab& symbol_table() { return mutable_table(); }

GiNaC::symbol declare_symbol(const std::string& name, const std::string& latex,
                             const std::string& where) {
  const bool identifier =
      !name.empty() && std::isalpha(static_cast<unsigned char>(name[0])) &&
      std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      });
  if (!identifier || name.size() > 32)
    throw InputError(fmt::format("{}: symbol name '{}' is not a name (a letter, then letters, "
                                 "digits or '_'; at most 32)",
                                 where, name.substr(0, 40)));
  auto& t = mutable_table();
  if (const auto it = t.find(name); it != t.end()) return ex_to<symbol>(it->second);
  if (t.size() >= 512) throw InputError(fmt::format("{}: more than 512 symbols", where));
  const symbol s = latex.empty() ? symbol(name) : symbol(name, latex);
  t[name] = s;
  return s;
}

namespace {
thread_local const std::set<std::string>* active_scope = nullptr;
}  // namespace

SymbolScope::SymbolScope(std::set<std::string> names) {
  if (active_scope) throw SolverError("symbol scopes do not nest");
  active_scope = new std::set<std::string>(std::move(names));
}
SymbolScope::~SymbolScope() {
  delete active_scope;
  active_scope = nullptr;
}

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> names = {"Fx", "Fz", "M", "X", "Y",
                                                 "mu", "l",  "r", "lambda"};
  return names;
}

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
    if (active_scope && is_a<symbol>(e) && !active_scope->contains(ex_to<symbol>(e).get_name()))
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

bool is_identically_zero(const ex& e) { return normal(expand(e)).is_zero(); }

const symbol& fx_over_fz() {
  static const symbol u("Fx/Fz", "\\frac{F_x}{F_z}");
  return u;
}

// ---- canonical printing -----------------------------------------------------
//
// GiNaC keeps the operands of sums and products in an order given by hash
// values that depend on addresses, and normal() picks the sign of numerator
// and denominator by a "leading" term in that order: the same expression can
// print as a-b or -b+a, (a-b)/(c-d) or (b-a)/(d-c) from one run to the next.
// This printer decides the form itself, from the expression's value-level
// structure only:
//   * a term is (rational coefficient) × Π base^exponent; every sum that is a
//     factor is made primitive (its integer content goes into the coefficient)
//     and given the sign with more positive terms (a tie: the sign that makes
//     its first term positive); equal bases are merged;
//   * factors in a product: the paper's parameters in a fixed order (μ k q λ l
//     Sp Sh d r r1 r2 r_a…r_f …), then sums of parameters, then the variables
//     (M Y Fz Fx X f1…f4); negative powers form the denominator;
//   * terms of a sum: those with variables first (by variable), then the rest,
//     fewer factors first (numbers first), ties by the factors' ranks and
//     texts; a sum that would open with a minus opens with its first positive
//     term instead (a - b, not -b + a).

namespace {

const symbol& unit_sp_d() {
  static const symbol u("Sp/d", "\\frac{S_p}{d}");
  return u;
}
const symbol& unit_sp_4r() {
  static const symbol u("Sp/(4*r)", "\\frac{S_p}{4 r}");
  return u;
}
bool is_unit(const ex& e) {
  return e.is_equal(unit_sp_d()) || e.is_equal(unit_sp_4r()) || e.is_equal(fx_over_fz());
}
ex unit_value(const ex& u) {
  const auto& s = symbols();
  if (u.is_equal(fx_over_fz())) return s.Fx / s.Fz;
  return u.is_equal(unit_sp_d()) ? s.Sp / s.d : s.Sp / (4 * s.r);
}

constexpr int kVariableRank = 1000;
int symbol_rank(const symbol& sym) {
  static const std::map<std::string, int> ranks = [] {
    const char* params[] = {"mu",  "k",   "q",   "lambda", "l",     "Sp",   "Sh",
                            "d",   "r",   "r1",  "r2",     "r_a",   "r_b",  "r_c",
                            "r_d", "r_e", "r_f", "A",      "B",     "alpha", "beta",
                            "gamma", "zeta", "m", "c",     "Sp/d",  "Sp/(4*r)"};
    const char* vars[] = {"M", "Y", "Fx/Fz", "Fz", "Fx", "X", "f1", "f2", "f3", "f4"};
    std::map<std::string, int> m;
    int i = 0;
    for (const char* n : params) m[n] = i++;
    i = kVariableRank;
    for (const char* n : vars) m[n] = i++;
    return m;
  }();
  const auto it = ranks.find(sym.get_name());
  return it == ranks.end() ? 500 : it->second;  // other symbols: after the paper's, by name
}

bool has_variable(const ex& e) {
  if (is_a<symbol>(e)) return symbol_rank(ex_to<symbol>(e)) >= kVariableRank;
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (has_variable(e.op(i))) return true;
  return false;
}

struct Factor {
  ex base;
  numeric expo;
  int cls = 0;       // 0 parameter symbol, 1 other without variables, 2 variable, 3 other
  int rank = 0;
  std::string text;  // canonical text of the base (the sort key)
};

struct Term {
  numeric coeff = 1;
  std::vector<Factor> factors;  // sorted
  std::string text;             // canonical text of the whole term (a tie-break)
};

std::string text_of(const ex& e);
std::string latex_of(const ex& e);
std::string term_text(const Term& t, bool& negative);

// Texts, terms and normalised sums of one print job, by expression: without
// them nested sums are decomposed again at every level (exponential in the
// depth; the fuzzer found inputs that took seconds). Kept while a top-level
// to_text/to_latex runs, dropped after.
struct PrintCache {
  std::map<ex, std::string, ex_is_less> text, latex;
  std::map<ex, Term, ex_is_less> terms;
  std::map<ex, std::pair<numeric, ex>, ex_is_less> sums;
  int depth = 0;
};
thread_local PrintCache cache;
struct CacheScope {
  CacheScope() { ++cache.depth; }
  ~CacheScope() {
    if (--cache.depth == 0) {
      cache.text.clear();
      cache.latex.clear();
      cache.terms.clear();
      cache.sums.clear();
    }
  }
  CacheScope(const CacheScope&) = delete;
  CacheScope& operator=(const CacheScope&) = delete;
};

bool factor_less(const Factor& a, const Factor& b) {
  if (a.cls != b.cls) return a.cls < b.cls;
  if (a.rank != b.rank) return a.rank < b.rank;
  if (a.text != b.text) return a.text < b.text;
  return b.expo < a.expo;
}

bool term_less(const Term& a, const Term& b) {
  std::vector<const Factor*> va, vb, pa, pb;
  for (const auto& f : a.factors) (f.cls >= 2 ? va : pa).push_back(&f);
  for (const auto& f : b.factors) (f.cls >= 2 ? vb : pb).push_back(&f);
  if (va.empty() != vb.empty()) return !va.empty();
  const auto lex = [](const std::vector<const Factor*>& x, const std::vector<const Factor*>& y) {
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
      if (factor_less(*x[i], *y[i])) return -1;
      if (factor_less(*y[i], *x[i])) return 1;
    }
    return x.size() < y.size() ? -1 : x.size() > y.size() ? 1 : 0;
  };
  if (const int c = lex(va, vb)) return c < 0;
  if (pa.size() != pb.size()) return pa.size() < pb.size();
  if (const int c = lex(pa, pb)) return c < 0;
  return a.text < b.text;
}

Term decompose(const ex& t);

std::vector<Term> ordered_terms(const ex& sum) {
  std::vector<Term> terms;
  for (std::size_t i = 0; i < sum.nops(); ++i) terms.push_back(decompose(sum.op(i)));
  std::sort(terms.begin(), terms.end(), term_less);
  return terms;
}

bool negative_real(const numeric& n) { return n.is_real() && n.is_negative(); }

// A sum as a factor: primitive, with the canonical sign: sum = scale · prim.
std::pair<numeric, ex> normalise_sum_uncached(const ex& sum);
std::pair<numeric, ex> normalise_sum(const ex& sum) {
  const CacheScope scope;
  const auto it = cache.sums.find(sum);
  if (it != cache.sums.end()) return it->second;
  auto out = normalise_sum_uncached(sum);
  cache.sums.emplace(sum, out);
  return out;
}
std::pair<numeric, ex> normalise_sum_uncached(const ex& sum) {
  const std::vector<Term> terms = ordered_terms(sum);
  numeric g = 0, l = 1;
  bool rational = true;
  int pos = 0, neg = 0;
  for (const auto& t : terms) {
    if (t.coeff.is_rational()) {
      g = gcd(g, t.coeff.numer());
      l = lcm(l, t.coeff.denom());
    } else {
      rational = false;
    }
    if (t.coeff.is_real()) ++(t.coeff.is_negative() ? neg : pos);
  }
  // Integer content only: (2*r1 + 2*r2) → 2*(r1 + r2), but Sp/2 - r stays.
  numeric scale = rational && !g.is_zero() && l.is_equal(1) ? g : numeric(1);
  if (neg > pos || (neg == pos && !terms.empty() && negative_real(terms.front().coeff)))
    scale = -scale;
  if (scale.is_equal(1)) return {scale, sum};
  ex prim = 0;
  for (std::size_t i = 0; i < sum.nops(); ++i) prim += sum.op(i) / scale;
  return {scale, prim};
}

void add_factor(Term& out, const ex& e, const numeric& expo) {
  const bool integer = expo.is_integer();
  if (is_a<numeric>(e) && integer) {
    out.coeff *= ex_to<numeric>(e).power(expo);
  } else if (is_a<mul>(e) && integer) {
    for (std::size_t i = 0; i < e.nops(); ++i) add_factor(out, e.op(i), expo);
  } else if (is_a<power>(e) && is_a<numeric>(e.op(1)) && integer &&
             !is_a<numeric>(e.op(0))) {
    add_factor(out, e.op(0), expo * ex_to<numeric>(e.op(1)));
  } else if (is_a<add>(e) && integer) {
    const auto [scale, prim] = normalise_sum(e);
    out.coeff *= scale.power(expo);
    out.factors.push_back({prim, expo, 0, 0, {}});
  } else {
    out.factors.push_back({e, expo, 0, 0, {}});
  }
}

Term decompose_uncached(const ex& t);
Term decompose(const ex& t) {
  const CacheScope scope;
  const auto it = cache.terms.find(t);
  if (it != cache.terms.end()) return it->second;
  Term out = decompose_uncached(t);
  cache.terms.emplace(t, out);
  return out;
}
Term decompose_uncached(const ex& t) {
  Term out;
  add_factor(out, t, 1);
  for (auto& f : out.factors) {
    if (is_a<symbol>(f.base)) {
      f.rank = symbol_rank(ex_to<symbol>(f.base));
      f.cls = f.rank >= kVariableRank ? 2 : 0;
      f.text = ex_to<symbol>(f.base).get_name();
    } else {
      f.cls = has_variable(f.base) ? 3 : 1;
      f.text = text_of(f.base);
    }
  }
  std::sort(out.factors.begin(), out.factors.end(), factor_less);
  std::vector<Factor> merged;
  for (auto& f : out.factors) {
    if (!merged.empty() && merged.back().text == f.text && merged.back().base.is_equal(f.base))
      merged.back().expo += f.expo;
    else
      merged.push_back(std::move(f));
  }
  out.factors.clear();
  for (auto& f : merged)
    if (!f.expo.is_zero()) out.factors.push_back(std::move(f));
  // GiNaC keeps a sum inside a product primitive: (Sp/2 - r)·f2 is stored as
  // (Sp - 2r)·f2/2. A denominator of the coefficient goes back into the only
  // sum factor when at least half its terms keep integer coefficients:
  // mu*(1 + lambda + Sp/(2*r)), not mu*(2 + 2*lambda + Sp/r)/2.
  if (out.coeff.is_rational() && !out.coeff.denom().is_equal(1)) {
    Factor* only = nullptr;
    int sums = 0;
    for (auto& f : out.factors)
      if (is_a<add>(f.base)) {
        ++sums;
        if (f.expo.is_equal(1)) only = &f;
      }
    if (sums == 1 && only) {
      const numeric q = out.coeff.denom();
      int integers = 0, total = 0;
      ex pushed = 0;
      for (std::size_t i = 0; i < only->base.nops(); ++i) {
        const ex part = only->base.op(i) / q;
        ++total;
        if (decompose(part).coeff.is_integer()) ++integers;
        pushed += part;
      }
      if (2 * integers >= total) {
        out.coeff *= q;
        only->base = pushed;
        only->text = text_of(pushed);
      }
    }
  }
  bool negative = false;
  out.text = term_text(out, negative);
  if (negative) out.text = "-" + out.text;
  return out;
}

// The form printers share: what goes above and below the fraction bar.
struct Style {
  bool latex;
  std::string times() const { return latex ? " " : "*"; }
  std::string paren(const std::string& s) const {
    return latex ? "\\left(" + s + "\\right)" : "(" + s + ")";
  }
};

std::string base_form(const ex& b, const Style& st) {
  return st.latex ? latex_of(b) : text_of(b);
}

bool is_sum(const ex& b) { return is_a<add>(b); }

// One factor base^|expo|; `alone` when it is the only item of its row.
std::string factor_form(const Factor& f, const numeric& e, bool alone, const Style& st) {
  const bool atomic = is_a<symbol>(f.base) ||
                      (is_a<numeric>(f.base) && ex_to<numeric>(f.base).is_nonneg_integer());
  std::string b = base_form(f.base, st);
  if (e.is_equal(1)) return is_sum(f.base) && !alone ? st.paren(b) : b;
  if (st.latex && e.is_equal(numeric(1, 2))) return "\\sqrt{" + b + "}";
  if (!atomic) b = st.paren(b);
  std::ostringstream es;
  es << e;
  if (st.latex) return b + "^{" + es.str() + "}";
  return b + (e.is_integer() ? "^" + es.str() : "^(" + es.str() + ")");
}

std::string number_form(const numeric& n) {
  std::ostringstream os;
  os << n;
  return os.str();
}

std::string term_form(const Term& t, bool& negative, const Style& st) {
  numeric c = t.coeff;
  negative = negative_real(c);
  if (negative) c = -c;
  bool others = false;
  for (const auto& f : t.factors)
    if (!is_unit(f.base)) others = true;
  if (!others && !t.factors.empty()) {
    // A block Sp/d alone in a term prints as itself, with its coefficient inside.
    ex value = c;
    for (const auto& f : t.factors) value *= pow(unit_value(f.base), f.expo);
    Term plain = decompose(value);
    bool ignored = false;
    return term_form(plain, ignored, st);
  }
  std::vector<std::string> num, den, units;
  std::vector<const Factor*> up, down;
  for (const auto& f : t.factors) {
    if (is_unit(f.base) && f.expo.is_equal(1)) units.push_back(base_form(f.base, st));
    else (f.expo.is_positive() ? up : down).push_back(&f);
  }
  std::string cnum, cden;
  if (c.is_rational()) {
    if (!c.numer().is_equal(1)) cnum = number_form(c.numer());
    if (!c.denom().is_equal(1)) cden = number_form(c.denom());
  } else if (!c.is_equal(1)) {
    cnum = st.paren(number_form(c));
  }
  if (!cnum.empty()) num.push_back(cnum);
  for (const Factor* f : up)
    num.push_back(factor_form(*f, f->expo, st.latex && up.size() == 1 && cnum.empty(), st));
  if (!cden.empty()) den.push_back(cden);
  for (const Factor* f : down)
    den.push_back(factor_form(*f, -f->expo, st.latex && down.size() == 1 && cden.empty(), st));
  const auto join = [&](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : st.times()) + x;
    return s;
  };
  std::string body = num.empty() ? "1" : join(num);
  if (!den.empty()) {
    if (st.latex) {
      body = "\\frac{" + body + "}{" + join(den) + "}";
    } else {
      // One factor (a symbol, number, power or parenthesised sum) needs no brackets.
      body += "/" + (den.size() == 1 ? den[0] : "(" + join(den) + ")");
    }
  }
  if (!units.empty()) body = (body == "1" ? "" : body + st.times()) + join(units);
  return body;
}

std::string term_text(const Term& t, bool& negative) { return term_form(t, negative, {false}); }

std::string sum_form(const ex& sum, const Style& st) {
  std::vector<Term> terms = ordered_terms(sum);
  if (!terms.empty() && negative_real(terms.front().coeff)) {
    // Not past the terms with variables: the slope term of a line stays first.
    const auto vars_of = [](const Term& t) {
      return std::any_of(t.factors.begin(), t.factors.end(),
                         [](const Factor& f) { return f.cls >= 2; });
    };
    const bool first_vars = vars_of(terms.front());
    const auto pos = std::find_if(terms.begin(), terms.end(), [&](const Term& t) {
      return !negative_real(t.coeff) && vars_of(t) == first_vars;
    });
    if (pos != terms.end()) std::rotate(terms.begin(), pos, pos + 1);
  }
  std::string s;
  for (const auto& t : terms) {
    bool negative = false;
    const std::string body = term_form(t, negative, st);
    if (s.empty()) s = (negative ? "-" : "") + body;
    else s += (negative ? " - " : " + ") + body;
  }
  return s;
}

std::string form(const ex& e, const Style& st) {
  if (is_a<add>(e)) return sum_form(e, st);
  if (is_a<lst>(e) || is_a<exprseq>(e)) {
    std::string s;
    for (std::size_t i = 0; i < e.nops(); ++i) s += (i ? ", " : "") + form(e.op(i), st);
    return st.latex ? "\\left\\{" + s + "\\right\\}" : "{" + s + "}";
  }
  if (is_a<relational>(e)) {
    const auto& rel = ex_to<relational>(e);
    const char* op = "=";
    if (rel.info(info_flags::relation_not_equal)) op = st.latex ? "\\neq" : "!=";
    else if (rel.info(info_flags::relation_less)) op = "<";
    else if (rel.info(info_flags::relation_less_or_equal)) op = st.latex ? "\\leq" : "<=";
    else if (rel.info(info_flags::relation_greater)) op = ">";
    else if (rel.info(info_flags::relation_greater_or_equal)) op = st.latex ? "\\geq" : ">=";
    return form(e.lhs(), st) + " " + op + " " + form(e.rhs(), st);
  }
  if (is_a<symbol>(e)) {
    if (!st.latex) return ex_to<symbol>(e).get_name();
    std::ostringstream os;
    os << latex << e << dflt;
    return os.str();
  }
  if (is_a<function>(e)) {
    std::string s;
    for (std::size_t i = 0; i < e.nops(); ++i) s += (i ? ", " : "") + form(e.op(i), st);
    const std::string name = ex_to<function>(e).get_name();
    const bool known = name == "sin" || name == "cos";
    return st.latex ? (known ? "\\" + name : "\\operatorname{" + name + "}") + st.paren(s)
                    : name + "(" + s + ")";
  }
  if (is_a<numeric>(e) || is_a<mul>(e) || is_a<power>(e)) {
    const Term t = decompose(e);
    bool negative = false;
    const std::string body = term_form(t, negative, st);
    return (negative ? "-" : "") + body;
  }
  std::ostringstream os;  // constants and other leaves: GiNaC's own (fixed) form
  if (st.latex) os << latex;
  os << e << dflt;
  return os.str();
}

std::string text_of(const ex& e) {
  const CacheScope scope;
  const auto it = cache.text.find(e);
  if (it != cache.text.end()) return it->second;
  return cache.text.emplace(e, form(e, {false})).first->second;
}
std::string latex_of(const ex& e) {
  const CacheScope scope;
  const auto it = cache.latex.find(e);
  if (it != cache.latex.end()) return it->second;
  return cache.latex.emplace(e, form(e, {true})).first->second;
}

// Factored numerator over factored denominator. factor() is only asked about
// sums, and its answer is checked: on a monomial like -mu*r_f it was seen to
// drop the sign in some runs (GiNaC 1.8).
ex tidy(const ex& e) {
  const ex n = normal(e);
  const ex nd = numer_denom(n);
  // The irreducible factors expanded: factor() returns them in a shape that
  // follows GiNaC's term order (k*(1 + lambda) or k + k*lambda).
  const auto expanded_factors = [](const ex& f) {
    const auto one = [](const ex& x) {
      if (is_a<power>(x)) return pow(expand(x.op(0)), x.op(1));
      return expand(x);
    };
    if (!is_a<mul>(f)) return one(f);
    ex out = 1;
    for (std::size_t i = 0; i < f.nops(); ++i) out *= one(f.op(i));
    return out;
  };
  // factor() is only worth its cost on the short polynomials a reader looks
  // at; on long ones it took seconds (found by the fuzzer) and gains nothing.
  const auto fac = [&](const ex& p) {
    const ex x = expand(p);
    // (Unfactored: expanded, the one form that does not follow GiNaC's order.)
    return is_a<add>(x) && x.nops() <= 12 ? expanded_factors(factor(p)) : x;
  };
  const ex out = fac(nd.op(0)) / fac(nd.op(1));
  return normal(out - n).is_zero() ? out : n;
}

bool is_identifier_char(char ch) {
  return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
}

// Adds proportional to r1 + r2 written as multiples of 2r (unequal pegs).
ex mean_r(const ex& e) {
  const auto& s = symbols();
  if (is_a<add>(e)) {
    const ex ratio = normal(e / (s.r1 + s.r2));
    if (is_a<numeric>(ratio)) return ratio * 2 * s.r;
  }
  if (e.nops() == 0 || is_a<numeric>(e) || is_a<symbol>(e)) return e;
  return e.map([](const ex& x) { return mean_r(x); });
}

// The coefficients of a polynomial in `vars`: monomial → coefficient.
void monomials(const ex& p, const std::vector<ex>& vars, std::size_t i, const ex& mono,
               std::vector<std::pair<ex, ex>>& out) {
  if (i == vars.size()) {
    if (!p.is_zero()) out.emplace_back(mono, p);
    return;
  }
  const int deg = p.degree(vars[i]);
  for (int k = deg; k >= 0; --k)
    monomials(p.coeff(vars[i], k), vars, i + 1, mono * pow(vars[i], k), out);
}

}  // namespace

ex pretty(const ex& e, const lst& vars) { return readable(e, {}, vars); }

int canonical_sign(const ex& sum) {
  if (!is_a<add>(sum)) return 1;
  const CacheScope scope;
  return normalise_sum(sum).first.is_negative() ? -1 : 1;
}

PaperTerms paper_terms_of(const std::string& text, bool unequal_pegs) {
  PaperTerms t;
  std::set<std::string> names;
  for (std::size_t i = 0; i < text.size();) {
    if (std::isalpha(static_cast<unsigned char>(text[i]))) {
      std::size_t j = i;
      while (j < text.size() && is_identifier_char(text[j])) ++j;
      names.insert(text.substr(i, j - i));
      i = j;
    } else {
      ++i;
    }
  }
  t.lambda = names.contains("lambda");
  t.d = names.contains("d") && !unequal_pegs;
  std::string compact;
  for (char ch : text)
    if (ch != ' ') compact += ch;
  t.sp_4r = compact.find("Sp/(4*r)") != std::string::npos;
  t.mean_r = unequal_pegs && names.contains("r");
  return t;
}

ex readable(const ex& e, const PaperTerms& t, const lst& vars) {
  const auto& s = symbols();
  ex x = e;
  const ex two_r = t.mean_r ? ex(s.r1 + s.r2) : ex(2 * s.r);
  if (t.lambda) x = x.subs(s.l == two_r * s.mu * s.lambda);
  ex unit;
  if (t.d && !t.mean_r) {
    x = x.subs(s.r == s.d / 2);
    x = x.subs(s.Sp == s.d * unit_sp_d());
    unit = unit_sp_d();
  } else if (t.sp_4r) {
    x = x.subs(s.Sp == 2 * two_r * unit_sp_4r());
    unit = unit_sp_4r();
  }
  x = normal(x);
  // First level: the monomials of `vars` (forces, wrench); second level, in
  // each coefficient: the blocks, Sp and λ.
  std::vector<ex> outer, inner_vars;
  for (const auto& v : vars)
    if (x.has(v)) outer.push_back(v);
  for (const ex& v : {unit, ex(s.Sp), ex(s.lambda)})
    if (!v.is_zero() && x.has(v)) inner_vars.push_back(v);
  const auto split = [](const ex& y, const std::vector<ex>& by) {
    const ex nd = numer_denom(normal(y));
    const ex num = expand(nd.op(0));
    std::vector<std::pair<ex, ex>> terms;  // (monomial, coefficient over the denominator)
    for (const auto& v : by)
      if (!num.is_polynomial(v)) return terms;
    monomials(num, by, 0, 1, terms);
    for (auto& [mono, c] : terms) c = c / nd.op(1);
    return terms;
  };
  const auto params = [&](const ex& y) -> ex {
    if (inner_vars.empty()) return tidy(y);
    const auto terms = split(y, inner_vars);
    if (terms.empty()) return tidy(y);
    // A factor common to every numerator stays outside: -mu*(1 + lambda + Sp/d).
    ex g = 0;
    for (const auto& [mono, c] : terms) g = g.is_zero() ? numer(normal(c)) : gcd(g, numer(normal(c)));
    if (terms.size() < 2 || g.is_zero() || is_a<numeric>(g)) g = 1;
    ex sum = 0;
    for (const auto& [mono, c] : terms) sum += tidy(c / g) * mono;
    const ex split_form = g.is_equal(1) ? sum : tidy(g) * sum;
    // One factored fraction when that is shorter: -(1 - q)*(Sp + 2*r2)/(4*(1 + q)).
    const ex single = tidy(y);
    // (Not when the print writes a block such as Sp/(4r): then its form is kept.)
    return unit.is_zero() && text_of(single).size() < text_of(split_form).size() ? single
                                                                                  : split_form;
  };
  ex out;
  if (outer.empty()) {
    out = params(x);
  } else {
    const auto terms = split(x, outer);
    if (terms.empty()) {
      out = tidy(x);
    } else {
      out = 0;
      for (const auto& [mono, c] : terms) out += params(c) * mono;
    }
  }
  if (t.mean_r) out = mean_r(out);
  return out;
}

std::string to_text(const ex& e) { return text_of(e); }
std::string to_latex(const ex& e) { return latex_of(e); }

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
    // Operands in the canonical order, not GiNaC's hash order: the rounding of
    // a double sum or product must not change from run to run.
    std::vector<std::pair<std::string, ex>> sorted;
    for (std::size_t i = 0; i < e.nops(); ++i) sorted.emplace_back(to_text(e.op(i)), e.op(i));
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Fn> ops;
    for (const auto& [text, op] : sorted) ops.push_back(compile(op, vars));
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
  if (is_a<function>(e) && e.nops() == 1) {
    const std::string name = ex_to<function>(e).get_name();
    Fn arg = compile(e.op(0), vars);
    if (name == "sin") return [arg](const double* x) { return std::sin(arg(x)); };
    if (name == "cos") return [arg](const double* x) { return std::cos(arg(x)); };
  }
  throw SolverError("cannot compile the expression " + to_text(e));
}

}  // namespace

Compiled::Compiled(const ex& e, const std::vector<symbol>& vars) : fn_(compile(e, vars)) {}

}  // namespace dualpeg::verify
