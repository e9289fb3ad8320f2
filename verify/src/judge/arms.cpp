// Judge of an arms step: each printed arm against |x| (friction) or |z|
// (normal force) of the contact it multiplies in the moment row (section.cpp).
#include <fmt/format.h>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

void judge(const Context& cx, const SectionFile& f, const Step& st, const Step::Arms&,
           StepResult& res, State& state) {
  const Section& sec = cx.section_of(f);
  res.holds = true;
  std::vector<Equation> correct;
  std::string notes;
  for (const auto& eq : st.printed) {
    const auto [names, value] =
        arm_chain(eq, sec.moment_row ? sec.moment_row->printed[0].lhs : ex(0));
    for (const auto& a : names) {
      const auto it = sec.arms.find(a);
      if (it == sec.arms.end()) {
        res.holds = false;
        notes = append(notes, fmt::format("{} {}", to_text(a), sec.arm_notes.count(to_text(a))
                                                                  ? sec.arm_notes.at(to_text(a))
                                                                  : "is not an arm of the row"));
        continue;
      }
      correct.push_back({a, {it->second}});
      if (!is_identically_zero(in_model_terms(value - it->second, f.pegs))) {
        res.holds = false;
        notes = append(notes, fmt::format("{} is the {}, {}", to_text(a),
                                          sec.arm_notes.at(to_text(a)), to_text(it->second)));
      }
    }
  }
  set_derived(res, correct);
  res.note = res.holds ? "each arm is |x| (friction) or |z| (normal force) of its contact" : notes;
  if (!res.holds) state.corrected = correct;
}

}  // namespace dualpeg::verify
