// Judge of a consequence: its premises substituted (and solved with lsolve),
// the difference normalised to zero — once from the printed premises
// ("follows") and once from the corrected ones ("holds"). A step printed
// without a readable operator also has its other readings judged.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

// The other readings of a step printed without a readable operator, against
// the corrected premises' map m.
void judge_readings(const Context& cx, const SectionFile& f, const Step& st, const exmap& m,
                    StepResult& res) {
  std::string s = fmt::format("printed without a readable operator; checked reading: {}",
                              st.printed_text);
  for (std::size_t i = 0; i < st.others.size(); ++i) {
    bool ok = true;
    for (const auto& eq : st.others[i])
      for (const auto& r : eq.rhs)
        if (!cx.zero(substituted(eq.lhs - r, m), f)) ok = false;
    s += fmt::format("; the reading {} {}", st.other_readings[i], ok ? "holds too" : "is wrong");
  }
  res.note = append(s, res.note);
}

}  // namespace

void judge(const Context& cx, const SectionFile& f, const Step& st,
           const Step::Consequence& c, StepResult& res, State& state) {
  const PaperTerms pt = terms_of(st, f);
  // The unknowns from the corrected premises: what the step is judged against.
  const exmap corrected = cx.solved_map(st, cx.gather(st, true, c.solve_for));
  const auto residuals = [&](const exmap& m) {
    bool ok = true;
    ex first_bad = 0;
    for (const auto& eq : st.printed)
      for (const auto& r : eq.rhs) {
        const ex d = cx.model_terms(substituted(eq.lhs - r, m), f);
        if (!is_identically_zero(d)) {
          if (ok) first_bad = d;
          ok = false;
        }
      }
    return std::pair{ok, first_bad};
  };
  const auto [holds, bad] = residuals(corrected);
  // Printed premises that cannot be solved (an inconsistent row) do not give the step.
  bool follows = false;
  try {
    follows = residuals(cx.solved_map(st, cx.gather(st, false, c.solve_for))).first;
  } catch (const dualpeg::InputError&) {
    follows = false;
  }
  res.holds = holds;
  res.follows = follows;
  // The correct form: each lhs from the corrected premises, keeping the
  // parameters the print uses (A, B, lambda …), and all the section's arm
  // names when the print is written in arms (r_a …).
  std::set<ex, ex_is_less> keep, used;
  for (const auto& eq : st.printed) {
    collect_symbols(eq.lhs, used);
    for (const auto& r : eq.rhs) collect_symbols(r, used);
  }
  for (const ex& name : used)
    if (display_rank(ex_to<symbol>(name).get_name()) < kVariableRank &&
        std::none_of(c.solve_for.begin(), c.solve_for.end(),
                     [&](const symbol& u) { return name.is_equal(u); }))
      keep.insert(name);
  if (!f.contacts.empty()) {
    const exmap& arms = cx.section_of(f).arms;
    if (std::any_of(arms.begin(), arms.end(), [&](const auto& a) { return used.contains(a.first); }))
      for (const auto& [arm, value] : arms) keep.insert(arm);
  }
  const exmap shown = cx.solved_map(st, cx.gather(st, true, c.solve_for, keep));
  std::vector<Equation> correct;
  std::string dt, dl;
  for (const auto& eq : st.printed) {
    ex v = substituted(eq.lhs, shown);
    if (v.is_equal(eq.lhs)) v = eq.last();  // not given by the premises: the print's own value
    if (!holds && v.is_equal(eq.last())) v = substituted(eq.lhs, corrected);
    v = normal(v);
    const Display d = show(eq.lhs, v, pt);
    dt += (dt.empty() ? "" : ", ") + d.text;
    dl += (dl.empty() ? "" : ",\\; ") + d.latex;
    correct.push_back({eq.lhs, {v}});
  }
  res.derived_text = dt;
  res.derived_latex = dl;
  if (!holds) {
    state.corrected = correct;
    // The first wrong member of the chain, and what one edit makes it right.
    std::string what;
    for (const auto& eq : st.printed) {
      for (const auto& r : eq.rhs)
        if (!cx.zero(substituted(eq.lhs - r, corrected), f)) {
          ex fixed;
          what = cx.explain(
              f, st, r,
              [&, lhs = eq.lhs](const ex& cand) { return substituted(lhs - cand, corrected); },
              &fixed);
          res.what = what;
          // The print with its one slip mended is the correct form a reader
          // compares most easily (when it is shorter than the derived one).
          if (!what.empty() && st.printed.size() == 1 && eq.rhs.size() == 1 &&
              to_text(fixed).size() < res.derived_text.size()) {
            res.derived_text = to_text(eq.lhs) + " = " + to_text(fixed);
            res.derived_latex = to_latex(eq.lhs) + " = " + to_latex(fixed);
          }
          break;
        }
      if (!what.empty()) break;
    }
    res.note = append(what, fmt::format("printed - correct = {}",
                                        to_text(readable(-bad, pt, main_vars()))));
    res.note = append(res.note, "(judged from the corrected premises)");
  }
  if (st.unparsed) judge_readings(cx, f, st, corrected, res);
}

}  // namespace dualpeg::verify
