// Judge of a row: the printed equilibrium row against the model's row of the
// section's contacts (model.hpp's model_rows), in the section's stated moment
// convention; proportional rows agree. A moment row that is right only in the
// other convention holds, with a note (the convention step fails instead).
#include <fmt/format.h>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

void judge(const Context& cx, const SectionFile& f, const Step& st, const Step::Row& row,
           StepResult& res, State& state) {
  const Section& sec = cx.section_of(f);
  const ex P = st.printed[0].lhs - st.printed[0].rhs[0];
  const int stated = stated_sign(f, row);
  const auto model_row = [&](int sign) {
    const ModelRows rows = model_rows(sec.plus, sign);
    return row.balance == Balance::X ? rows.x : row.balance == Balance::Z ? rows.z : rows.moment;
  };
  const auto proportional = [&](const ex& model) {
    const ex ratio = normal(cx.model_terms(P, f) / in_model_terms(model, f.pegs));
    return is_a<numeric>(ratio) && !ratio.is_zero();
  };
  ex model = model_row(stated);
  res.holds = proportional(model);
  if (!res.holds && row.balance == Balance::Moment && sec.physical_sign != 0 &&
      sec.physical_sign != stated && proportional(model_row(sec.physical_sign))) {
    res.holds = true;
    model = model_row(sec.physical_sign);
    res.note = fmt::format("the {} row of the model (not a {} row: see {})",
                           conv_symbol(sec.physical_sign), conv_symbol(stated), row.convention);
  }
  const Equation eq{pretty(model, main_vars()), {0}};
  set_derived(res, {eq});
  if (!res.holds) {
    const ex diffr = pretty(cx.model_terms(P, f) - in_model_terms(model, f.pegs), main_vars());
    // The applied load (Fx, Fz or M) has coefficient ±1 in a printed row: the
    // scale between the print and the model row.
    const auto& s = symbols();
    const ex load = row.balance == Balance::X   ? ex(s.Fx)
                    : row.balance == Balance::Z ? ex(s.Fz)
                                                : ex(s.M);
    const ex m_model = in_model_terms(model, f.pegs);
    const ex scale = m_model.coeff(load, 1).is_zero() ? ex(1) : ex(1 / m_model.coeff(load, 1));
    const std::string what = cx.explain(f, st, P, [&](const ex& cand) {
      return cand - expand(cand).coeff(load, 1) * scale * m_model;
    });
    res.what = what;
    res.note = append(what, fmt::format("the model row ({}) is {} = 0; printed - model = {}",
                                        row.balance == Balance::Moment
                                            ? conv_symbol(stated)
                                            : std::string(balance_name(row.balance)),
                                        to_text(eq.lhs), to_text(diffr)));
    state.corrected = {eq};
  }
}

}  // namespace dualpeg::verify
