// The one printer of the checker (text and LaTeX, canonical order) and the
// readable forms in the paper's terms (expr.hpp).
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
//   * factors in a product: the built-in parameters in the order of the
//     symbol table (symbols.cpp: μ k q λ l Sp Sh d r r1 r2), then every other
//     name (a manifest's: r_a, A, α …) by name, then sums of parameters, then
//     the variables (M Y Fz Fx X f1 f2 …); negative powers form the
//     denominator;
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

// The printer's own blocks sit beside the symbols of their meaning: Sp/d and
// Sp/(4r) after every parameter (a manifest's too), Fx/Fz between Y and Fz.
int symbol_rank(const symbol& sym) {
  if (sym.is_equal(unit_sp_d())) return kOtherRank + 1;
  if (sym.is_equal(unit_sp_4r())) return kOtherRank + 2;
  if (sym.is_equal(fx_over_fz())) return display_rank("Y") + 1;
  return display_rank(sym.get_name());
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

std::string to_text(const std::vector<Equation>& eqs) {
  std::string s;
  for (const auto& e : eqs) s += (s.empty() ? "" : ", ") + to_text(e);
  return s;
}

std::string to_latex(const std::vector<Equation>& eqs) {
  std::string s;
  for (const auto& e : eqs) s += (s.empty() ? "" : ",\\; ") + to_latex(e);
  return s;
}


}  // namespace dualpeg::verify
