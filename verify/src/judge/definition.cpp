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

// The quantity d defines (its meaning) on the line M(Fx, Fz).
ex meaning_value(const Context& cx, const SectionFile& f, const Step::Definition& d,
                 const ex& M) {
  const auto& s = symbols();
  if (d.meaning == Meaning::Coefficient) {
    const symbol u("u"), v("v");
    const ex sol = lsolve(lst{d.of == u, d.other == v}, lst{s.Fx, s.Fz});
    const ex Muv = expand(normal(cx.model_terms(M, f).subs(sol)));
    return d.sign * normal(Muv.coeff(u, 1));
  }
  const ex Y = normal(cx.model_terms(M, f).subs(s.Fx == s.X * s.Fz) / (s.r * s.Fz));
  const ex y = f.pegs == Pegs::Unequal ? in_model_terms(Y, f.pegs) : Y;
  const ex m = normal(diff(y, s.X)), c = normal(y.subs(s.X == 0));
  switch (d.meaning) {
    case Meaning::Value: return d.sign * normal(m * d.at + c);
    case Meaning::Intercept: return d.sign * c;
    case Meaning::Slope: return d.sign * m;
    case Meaning::XCrossing: return d.sign * normal(-c / m);
    default: throw SolverError("meaning " + std::string(meaning_name(d.meaning)));
  }
}

// The meaning in words: "-(value of the + line at X = -1/mu)".
std::string describe_meaning(const Step::Definition& d) {
  const std::string sg = d.sign < 0 ? "-" : "";
  if (d.meaning == Meaning::Coefficient)
    return fmt::format("{}coefficient of ({}) in M = A({}) + B({})", sg, to_text(d.of),
                       to_text(d.of), to_text(d.other));
  const std::string line = d.minus_tilt ? "the - tilt's line" : "the + line";
  if (d.meaning == Meaning::Value)
    return fmt::format("{}(value of {} at X = {})", sg, line, to_text(d.at));
  if (d.meaning == Meaning::Intercept) return sg + "intercept of " + line;
  if (d.meaning == Meaning::Slope) return sg + "slope of " + line;
  return sg + "X-axis crossing -c/m of " + line;
}

// λ = l/(2rμ) (or its unequal-pegs form) against lib's Geometry::lambda() on
// random geometries.
void judge_abbreviation(const SectionFile& f, const Equation& eq, StepResult& res) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.1, 5.0);
  bool ok = true;
  for (int i = 0; i < 20 && ok; ++i) {
    Geometry g;  // drawn in the order mu, l, r1, r2
    g.friction.mu = U(rng) / 5;
    g.l = U(rng);
    g.r1 = U(rng);
    g.r2 = U(rng);
    g.sh = 1;
    if (f.pegs == Pegs::Equal) g.r2 = g.r1;
    g.sp = g.r1 + g.r2 + U(rng);
    const auto& s = symbols();
    const ex v = evalf(in_model_terms(eq.last(), f.pegs)
                           .subs(lst{s.mu == g.friction.mu, s.l == g.l, s.r == g.r(), s.r1 == g.r1,
                                     s.r2 == g.r2, s.Sp == g.sp}));
    ok = is_a<numeric>(v) && std::abs(ex_to<numeric>(v).to_double() - g.lambda()) <=
                                 1e-12 * std::max(1.0, g.lambda());
  }
  res.holds = ok;
  res.follows = ok;
  set_derived(res, {eq});
  res.note = ok ? "the lambda of lib's Geometry::lambda()" : "differs from Geometry::lambda()";
}

// A tied force (f3 = k f1) against the model's tie of the section's contacts.
void judge_tie(const Context& cx, const SectionFile& f, const Equation& eq, StepResult& res,
               State& state) {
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
}

// A quantity of a line: on the model line (holds) and on the line of the
// printed premises (follows).
void judge_line_quantity(const Context& cx, const SectionFile& f, const Step& st,
                         const Step::Definition& d, StepResult& res, State& state) {
  const Equation& eq = st.printed[0];
  const PaperTerms pt = terms_of(st, f);
  const auto& s = symbols();
  const Section& sec = cx.section_of(f);
  const ex correct =
      meaning_value(cx, f, d, (d.minus_tilt ? sec.line_minus : sec.line_plus).moment(s.r));
  ex printed_m = 0;
  bool printed_ok = true;
  try {
    printed_m = cx.premise_moment(st, false);
  } catch (const dualpeg::InputError&) {
    printed_ok = false;
  }
  // The other tilt of a printed "+" line: its point reflection, M'(Fx, Fz) = -M(-Fx, Fz).
  if (d.minus_tilt) printed_m = -printed_m.subs(s.Fx == -s.Fx);
  res.holds = cx.zero(eq.last() - correct, f);
  res.follows = printed_ok && cx.zero(eq.last() - meaning_value(cx, f, d, printed_m), f);
  const Display shown = show(eq.lhs, correct, pt);
  res.derived_text = shown.text;
  res.derived_latex = shown.latex;
  if (!res.holds) {
    state.corrected = {{eq.lhs, {correct}}};
    const std::string what =
        cx.explain(f, st, eq.last(), [&](const ex& cand) { return cand - correct; });
    res.what = what;
    res.note = append(
        what, fmt::format("{} = {} of the model line; printed - correct = {}", to_text(eq.lhs),
                          describe_meaning(d),
                          to_text(readable(cx.model_terms(eq.last() - correct, f), pt))));
  } else {
    res.note = describe_meaning(d) + " of the model line";
  }
}

}  // namespace

void judge(const Context& cx, const SectionFile& f, const Step& st, const Step::Definition& d,
           StepResult& res, State& state) {
  const Equation& eq = st.printed[0];
  switch (d.meaning) {
    case Meaning::Name:
      // A name for an expression: true by definition; what rests on it is judged.
      res.holds = true;
      res.follows = true;
      set_derived(res, {eq});
      res.note = "a name (true by definition)";
      return;
    case Meaning::Gap: judge_gap(st, d, res, state); return;
    case Meaning::Abbreviation: judge_abbreviation(f, eq, res); return;
    case Meaning::Tie: judge_tie(cx, f, eq, res, state); return;
    default: judge_line_quantity(cx, f, st, d, res, state); return;
  }
}

}  // namespace dualpeg::verify
