// Judge of a claim about the model lines: a slope that depends on a load
// ratio, a constant slope, a slide region that shrinks, a fan of lines through
// one point (cone, apex), lines homogeneous in the wrench. Claims decided on
// samples (least, wedging): sampled_claim.cpp.
#include <fmt/format.h>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

// "2.4:k": the section and the parameter (any declared name).
std::pair<std::string, symbol> split_on(const std::string& o) {
  const auto c = o.rfind(':');
  return {o.substr(0, c), ex_to<symbol>(symbol_table().at(o.substr(c + 1)))};
}

// Sign of e on the manifest's domain (Domain: its positive symbols, and each
// bounded symbol S >= b written S = b + s, s > 0: the sign holds for S > b,
// at S = b it may be zero): -1/+1 when every
// coefficient of numerator and denominator, as polynomials in those positive
// variables, has one sign; 0 when this test cannot decide (a symbol of unknown
// sign left, or mixed signs).
int proved_sign(const ex& e, const SectionFile& f) {
  ex x = in_model_terms(e, f.pegs);
  lst positive;
  for (const auto& p : f.domain.positive) positive.append(p);
  exmap bounded;
  for (std::size_t i = 0; i < f.domain.at_least.size(); ++i) {
    const auto& [sym, bound] = f.domain.at_least[i];
    const symbol gap(fmt::format("s{}", i));
    bounded[sym] = in_model_terms(bound, f.pegs) + gap;
    positive.append(gap);
  }
  x = normal(x.subs(bounded));
  const auto poly_sign = [&](const ex& p) {
    const ex ex_p = expand(p);
    int sg = 0;
    const auto term_sign = [&](const ex& t) {
      ex c = t;
      for (const auto& v : positive) c = c.subs(v == 1);  // a monomial's numeric coefficient
      c = evalf(c);
      if (!is_a<numeric>(c)) return 0;
      return ex_to<numeric>(c).is_positive() ? 1 : ex_to<numeric>(c).is_negative() ? -1 : 0;
    };
    if (is_a<add>(ex_p)) {
      for (std::size_t i = 0; i < ex_p.nops(); ++i) {
        const int t = term_sign(ex_p.op(i));
        if (t == 0 || (sg != 0 && t != sg)) return 0;
        sg = t;
      }
      return sg;
    }
    return term_sign(ex_p);
  };
  const int n = poly_sign(numer(x)), d = poly_sign(denom(x));
  return n * d;
}

}  // namespace

void judge(const Context& cx, const SectionFile&, const Step& st, const Step::Claim& c,
           StepResult& res, State&) {
  res.printed_latex = st.text;
  res.printed_text = st.text;
  const auto& s = symbols();
  std::string derived, note;
  bool ok = true;
  if (c.claim == ClaimKind::Least || c.claim == ClaimKind::Wedging) {
    judge_sampled_claim(cx, st, c, res);
    return;
  }
  if (c.claim == ClaimKind::SlopeDepends || c.claim == ClaimKind::Shrinks ||
      c.claim == ClaimKind::Cone) {
    for (const auto& o : c.on) {
      const auto [name, p] = split_on(o);
      const Section& sec = cx.section_of(st, name);
      const Pegs pegs = sec.file->pegs;
      const SymbolicLine& L = sec.line_plus;
      if (c.claim == ClaimKind::SlopeDepends) {
        const ex dm = in_model_terms(diff(L.m, p), pegs);
        const bool dep = !is_identically_zero(dm);
        ok = ok && dep;
        derived = append(derived, fmt::format("{}: dm/d{} = {}", name, to_text(p),
                                              to_text(readable(dm, {}))));
      } else if (c.claim == ClaimKind::Shrinks) {
        // Both tilt lines over |X| <= 1/mu: area = (2/mu)(c+ - c-) while c+ > c-.
        const ex area = 2 / s.mu * (sec.line_plus.c - sec.line_minus.c);
        const ex da = in_model_terms(diff(area, p), pegs);
        const int sg = proved_sign(da, *sec.file);
        ok = ok && sg < 0;
        derived = append(derived, fmt::format("{}: d(area)/d{} = {} ({})", name, to_text(p),
                                              to_text(readable(da, {})),
                                              sg < 0   ? "< 0 on the manifest's domain"
                                              : sg > 0 ? "> 0"
                                                       : "sign not decided"));
      } else {
        const ex x0 = normal(-diff(L.c, p) / diff(L.m, p));
        const bool apex = is_identically_zero(in_model_terms(diff(x0, p), pegs));
        ok = ok && apex;
        const ex y0 = in_model_terms(L.m * x0 + L.c, pegs);
        derived = append(derived, apex ? fmt::format("{}: fan in {} through ({}, {})", name,
                                                     to_text(p), to_text(normal(x0)),
                                                     to_text(readable(y0, with_lambda(pegs))))
                                       : fmt::format("{}: the lines in {} share no point", name,
                                                     to_text(p)));
      }
    }
    note = c.claim == ClaimKind::Shrinks ? "area of the slide region between the two tilt lines, "
                                   "(2/mu)(c+ - c-), while it is not empty"
                                 : "";
  } else if (c.claim == ClaimKind::ConstantSlope) {
    for (const auto& name : c.sections) {
      const Section& sec = cx.section_of(st, name);
      const Pegs pegs = sec.file->pegs;
      const SymbolicLine& L = sec.line_plus;
      // The slope is constant when no parameter of the contacts' ties
      // (the load split k, q … of the section) occurs in it.
      std::set<ex, ex_is_less> ties;
      for (const auto& ct : sec.plus) collect_symbols(ct.ratio, ties);
      bool constant = true;
      for (const auto& p : ties) constant = constant && !L.m.has(p);
      const bool parallel =
          is_identically_zero(in_model_terms(L.m - sec.line_minus.m, pegs));
      ok = ok && constant && parallel;
      derived = append(derived, fmt::format("{}: m = {} for both tilts{}", name,
                                            to_text(readable(L.m, with_lambda(pegs))),
                                            constant && parallel ? "" : " (NOT)"));
    }
  } else if (c.claim == ClaimKind::Homogeneous) {
    const symbol t("t");
    for (const auto& name : c.sections) {
      const Section& sec = cx.section_of(st, name);
      for (const SymbolicLine* L : {&sec.line_plus, &sec.line_minus}) {
        const ex R = L->vertical ? ex(s.Fx - L->x * s.Fz) : ex(s.M - L->moment(s.r));
        const ex Rt = R.subs(lst{s.Fx == t * s.Fx, s.Fz == t * s.Fz, s.M == t * s.M});
        ok = ok && is_identically_zero(Rt - t * R);
      }
    }
    derived = ok ? "each line's relation in (Fx, Fz, M) is homogeneous of degree 1: the point "
                   "(Fx/Fz, M/(r Fz)) alone decides"
                 : "a line is not homogeneous in the wrench";
  } else if (c.claim == ClaimKind::Apex) {
    const Section& sec = cx.section_of(st, c.sections[0]);
    const Pegs pegs = sec.file->pegs;
    const auto apexes = [&]() {
      std::vector<std::pair<ex, ex>> out;
      for (const SymbolicLine* L : {&sec.line_plus, &sec.line_minus})
        for (const auto& fan : c.fans) {
          const symbol p = ex_to<symbol>(symbol_table().at(fan));
          const ex x0 = normal(-diff(L->c, p) / diff(L->m, p));
          out.emplace_back(in_model_terms(x0, pegs), in_model_terms(L->m * x0 + L->c, pegs));
        }
      return out;
    }();
    const auto judge = [&](bool corrected) {
      exmap names;
      for (const auto& id : st.rests_on)
        for (const auto& eq : corrected ? cx.state(id).corrected : cx.state(id).printed)
          if (is_a<symbol>(eq.lhs)) names[eq.lhs] = eq.last();
      bool all = true;
      std::string which;
      for (std::size_t i = 0; i < c.points.size(); ++i) {
        const ex px = in_model_terms(c.points[i].first.subs(names), pegs);
        const ex py = in_model_terms(c.points[i].second.subs(names), pegs);
        bool hit = false;
        for (const auto& [ax, ay] : apexes)
          if (is_identically_zero(px - ax) && is_identically_zero(py - ay)) hit = true;
        all = all && hit;
        if (!hit) which = append(which, c.point_text[i]);
      }
      return std::pair{all, which};
    };
    const auto [printed_ok, missed] = judge(false);
    const auto [corrected_ok, missed_c] = judge(true);
    ok = printed_ok;
    res.corrected_holds = corrected_ok;
    for (std::size_t i = 0; i < apexes.size(); ++i)
      derived =
          append(derived, fmt::format("{} tilt, fan in {}: apex ({}, {})",
                                      i < c.fans.size() ? "+" : "-", c.fans[i % c.fans.size()],
                                      to_text(readable(apexes[i].first, with_lambda(pegs))),
                                      to_text(readable(apexes[i].second, with_lambda(pegs)))));
    if (!printed_ok)
      note = fmt::format("not an apex of the model fans: {}", missed);
    if (!printed_ok && !corrected_ok)
      note = append(note, fmt::format("with the corrected premises still not: {}", missed_c));
    // Inheritance for claims: judged with the corrected premises.
    res.holds = ok;
    res.derived_text = derived;
    res.derived_latex = derived;
    res.note = note;
    return;
  }
  res.holds = ok;
  res.derived_text = derived;
  res.derived_latex = derived;
  res.note = note;
}

}  // namespace dualpeg::verify
