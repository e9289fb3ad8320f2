// What the judges show: derived forms in the paper's terms, notes, and the
// symbols of an expression in a stable order.
#include <algorithm>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

std::string append(const std::string& a, const std::string& b) {
  return a.empty() ? b : b.empty() ? a : a + "; " + b;
}

std::string conv_symbol(int sign) { return sign > 0 ? "ccw (↶+)" : "cw (↷+)"; }

lst main_vars() {
  const auto& s = symbols();
  return lst{s.M, s.Fx, s.Fz, s.f[0], s.f[1], s.f[2], s.f[3]};
}

PaperTerms terms_of(const Step& st, const SectionFile& f) {
  return paper_terms_of(st.printed_text, f.pegs == Pegs::Unequal);
}

PaperTerms with_lambda(Pegs pegs) {
  PaperTerms t;
  t.lambda = true;
  t.mean_r = pegs == Pegs::Unequal;
  return t;
}

Display show(const ex& lhs, const ex& value, const PaperTerms& t) {
  const auto& s = symbols();
  ex v;
  // A line: value homogeneous of degree 0 in (Fx, Fz) and linear in X.
  if (value.has(s.Fx) && value.has(s.Fz) && !value.has(s.M)) {
    const ex y = normal(value.subs(s.Fx == s.X * s.Fz));
    if (!y.has(s.Fz) && normal(diff(y, s.X, 2)).is_zero())
      v = readable(diff(y, s.X), t) * fx_over_fz() + readable(y.subs(s.X == 0), t);
  }
  if (v.is_zero()) v = readable(value, t, lst{s.M, s.Fz, s.Fx, s.f[0], s.f[1], s.f[2], s.f[3]});
  return {to_text(lhs) + " = " + to_text(v), to_latex(lhs) + " = " + to_latex(v), v};
}

void set_derived(StepResult& res, const std::vector<Equation>& eqs) {
  res.derived_text = to_text(eqs);
  res.derived_latex = to_latex(eqs);
}

}  // namespace dualpeg::verify
