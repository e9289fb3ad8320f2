// Judge of an approximation: NAME = form, with NAME defined exactly by its
// premise; exact − form must vanish to the step's order in its variable
// (GiNaC series at variable = 0).
#include <fmt/format.h>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {
// e's series in v at 0, to the order, as a polynomial.
ex truncated(const ex& e, const symbol& v, int order) {
  return normal(series_to_poly(e.series(v == 0, order + 1)));
}
}  // namespace

void judge(const Context& cx, const SectionFile& f, const Step& st,
           const Step::Approximation& a, StepResult& res, State& state) {
  const Equation& eq = st.printed[0];
  const auto exact_of = [&](bool corrected) {
    const ex e = substituted(eq.lhs, cx.gather(st, corrected).map);
    if (e.is_equal(eq.lhs))
      throw InputError(fmt::format("{}: step '{}': its premise {} does not define {}", st.where,
                                   st.id, st.rests_on[0], to_text(eq.lhs)));
    return e;
  };
  const ex exact = exact_of(true);
  const auto holds_for = [&](const ex& x) {
    return cx.zero(truncated(x - eq.last(), a.variable, a.order), f);
  };
  res.holds = holds_for(exact);
  res.follows = holds_for(exact_of(false));
  const ex correct = expand(truncated(exact, a.variable, a.order));
  const Equation shown{eq.lhs, {collect(correct, lst{a.variable}, true)}};
  set_derived(res, {shown});
  const std::string order_words =
      fmt::format("exact - form = O({}^{})", to_text(a.variable), a.order + 1);
  if (res.holds) {
    res.note = fmt::format("{} ({} of {} at {} = 0)", order_words,
                           a.order == 1 ? "first-order series" : "series", st.rests_on[0],
                           to_text(a.variable));
    return;
  }
  state.corrected = {{eq.lhs, {correct}}};
  // A form that is a polynomial of the order is right exactly when it
  // equals the truncated series: the residual of the slip search.
  const std::string what =
      cx.explain(f, st, eq.last(), [&](const ex& cand) { return expand(cand - correct); });
  res.what = what;
  res.note = append(what, fmt::format("to order {} in {}: printed - series = {}", a.order,
                                      to_text(a.variable),
                                      to_text(expand(truncated(eq.last() - exact, a.variable,
                                                               a.order)))));
}

}  // namespace dualpeg::verify
