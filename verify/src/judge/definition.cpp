// Judge of a definition: a line's quantity (coefficient, value at a point,
// intercept, slope, X-crossing) evaluated on the model line and on the line
// of the printed premises; a tie against the model's tied force; λ against
// lib's Geometry::lambda(); a name holds by definition; a gap: gap.cpp.
#include <fmt/format.h>

#include <random>

#include "dualpeg/geometry.hpp"

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

// The quantity st defines (its meaning) on the line M(Fx, Fz).
ex meaning_value(const Context& cx, const SectionFile& f, const Step& st, const ex& M) {
  const auto& s = symbols();
  if (st.meaning == "coefficient") {
    const symbol u("u"), v("v");
    const ex sol = lsolve(lst{st.of == u, st.other == v}, lst{s.Fx, s.Fz});
    const ex Muv = expand(normal(cx.model_terms(M, f).subs(sol)));
    return st.sign * normal(Muv.coeff(u, 1));
  }
  const ex Y = normal(cx.model_terms(M, f).subs(s.Fx == s.X * s.Fz) / (s.r * s.Fz));
  const ex y = f.pegs == Pegs::Unequal ? in_model_terms(Y, f.pegs) : Y;
  const ex m = normal(diff(y, s.X)), c = normal(y.subs(s.X == 0));
  if (st.meaning == "value") return st.sign * normal(m * st.at + c);
  if (st.meaning == "intercept") return st.sign * c;
  if (st.meaning == "slope") return st.sign * m;
  if (st.meaning == "x-crossing") return st.sign * normal(-c / m);
  throw SolverError("meaning " + st.meaning);
}

// The meaning in words: "-(value of the + line at X = -1/mu)".
std::string describe_meaning(const Step& st) {
  const std::string sg = st.sign < 0 ? "-" : "";
  if (st.meaning == "coefficient")
    return fmt::format("{}coefficient of ({}) in M = A({}) + B({})", sg, to_text(st.of),
                       to_text(st.of), to_text(st.other));
  const std::string line = st.minus_tilt ? "the - tilt's line" : "the + line";
  if (st.meaning == "value")
    return fmt::format("{}(value of {} at X = {})", sg, line, to_text(st.at));
  if (st.meaning == "intercept") return sg + "intercept of " + line;
  if (st.meaning == "slope") return sg + "slope of " + line;
  return sg + "X-axis crossing -c/m of " + line;
}

}  // namespace

void judge_definition(const Context& cx, const SectionFile& f, const Step& st, StepResult& res,
                      State& state) {
  const Equation& eq = st.printed[0];
  const PaperTerms pt = terms_of(st, f);
  if (st.meaning == "name") {
    // A name for an expression: true by definition; what rests on it is judged.
    res.holds = true;
    res.follows = true;
    set_derived(res, {eq});
    res.note = "a name (true by definition)";
    return;
  }
  if (st.meaning == "gap") {
    judge_gap(st, res, state);
    return;
  }
  if (st.meaning == "abbreviation") {
    // Against lib's number (Geometry::lambda) on random geometries.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> U(0.1, 5.0);
    bool ok = true;
    for (int i = 0; i < 20 && ok; ++i) {
      Geometry g{U(rng) / 5, U(rng), U(rng), U(rng), 0, 1};
      if (f.pegs == Pegs::Equal) g.r2 = g.r1;
      g.sp = g.r1 + g.r2 + U(rng);
      const auto& s = symbols();
      const ex v = evalf(in_model_terms(eq.last(), f.pegs)
                             .subs(lst{s.mu == g.mu, s.l == g.l, s.r == g.r(), s.r1 == g.r1,
                                       s.r2 == g.r2, s.Sp == g.sp}));
      ok = is_a<numeric>(v) && std::abs(ex_to<numeric>(v).to_double() - g.lambda()) <=
                                   1e-12 * std::max(1.0, g.lambda());
    }
    res.holds = ok;
    res.follows = ok;
    set_derived(res, {eq});
    res.note = ok ? "the lambda of lib's Geometry::lambda()" : "differs from Geometry::lambda()";
    return;
  }
  if (st.meaning == "tie") {
    const Section& sec = cx.section_of(f);
    std::string name = to_text(eq.lhs);
    const SymbolicContact* tied = nullptr;
    for (const auto& c : sec.plus)
      if (c.name == name && c.tied_to >= 0) tied = &c;
    if (!tied) {
      res.holds = false;
      res.note = "the model ties no force " + name;
      return;
    }
    const auto& base = sec.plus[static_cast<std::size_t>(tied->tied_to)];
    const ex model = tied->ratio * base.force;
    res.holds = is_identically_zero(eq.last() - model);
    res.follows = res.holds;
    set_derived(res, {{eq.lhs, {model}}});
    res.note = fmt::format("{} and {} have the same normal direction n = {}{}", base.name,
                           tied->name, to_text(base.n), tied->n.is_equal(base.n) ? "" : " (NOT)");
    if (!tied->n.is_equal(base.n)) res.holds = false;
    if (!res.holds) state.corrected = {{eq.lhs, {model}}};
    return;
  }
  const Section& sec = cx.section_of(f);
  const ex correct = meaning_value(
      cx, f, st, (st.minus_tilt ? sec.line_minus : sec.line_plus).moment(symbols().r));
  ex printed_m = 0;
  bool printed_ok = true;
  try {
    printed_m = cx.premise_moment(st, false);
  } catch (const dualpeg::InputError&) {
    printed_ok = false;
  }
  // The other tilt of a printed "+" line: its point reflection, M'(Fx, Fz) = -M(-Fx, Fz).
  if (st.minus_tilt) printed_m = -printed_m.subs(symbols().Fx == -symbols().Fx);
  res.holds = cx.zero(eq.last() - correct, f);
  res.follows = printed_ok && cx.zero(eq.last() - meaning_value(cx, f, st, printed_m), f);
  const Display d = show(eq.lhs, correct, pt);
  res.derived_text = d.text;
  res.derived_latex = d.latex;
  if (!res.holds) {
    state.corrected = {{eq.lhs, {correct}}};
    const std::string what = cx.explain(f, st, eq.last(), [&](const ex& cand) { return cand - correct; });
    res.what = what;
    res.note = append(what, fmt::format("{} = {} of the model line; printed - correct = {}",
                                        to_text(eq.lhs), describe_meaning(st),
                                        to_text(readable(cx.model_terms(eq.last() - correct, f), pt))));
  } else {
    res.note = describe_meaning(st) + " of the model line";
  }
}

// The exact signed gap of a site (parts.hpp), written in x0, l, theta, R1,

}  // namespace dualpeg::verify
