// A section's contact model as its steps are judged against it: the sliding
// lines of both tilts, the correct arm of each arm name the moment row prints,
// and the moment convention in which that row is physical.
#include <fmt/format.h>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

ArmChain arm_chain(const Equation& eq, const ex& row) {
  const auto is_arm = [&](const ex& e) { return is_a<symbol>(e) && row.has(e); };
  ArmChain out{{eq.lhs}, eq.last()};
  for (std::size_t j = eq.rhs.size(); j-- > 0;)
    if (!is_arm(eq.rhs[j])) {
      out.value = eq.rhs[j];
      break;
    }
  for (const ex& e : eq.rhs)
    if (is_arm(e) && !e.is_equal(out.value)) out.names.push_back(e);
  return out;
}

const Step* find_step(const SectionFile& f, const std::string& id) {
  for (const auto& s : f.steps)
    if (s.id == id) return &s;
  return nullptr;
}

int stated_sign(const SectionFile& f, const Step::Row& row) {
  if (row.convention == "ccw") return 1;
  const Step* conv = find_step(f, row.convention);
  return conv ? conv->as<Step::Convention>().moment_sign : 1;
}

Section prepare_section(const SectionFile& f) {
  Section sec;
  sec.file = &f;
  sec.plus = f.contacts;
  sec.minus = f.mirrored;
  sec.line_plus = sliding_line(sec.plus, symbols().r);
  sec.line_minus = sliding_line(sec.minus, symbols().r);
  for (const auto& s : f.steps)
    if (const auto* row = std::get_if<Step::Row>(&s.body); row && row->balance == Balance::Moment)
      sec.moment_row = &s;
  if (!sec.moment_row) return sec;
  const ex P = expand(sec.moment_row->printed[0].lhs - sec.moment_row->printed[0].rhs[0]);
  // Arms: the contact and the component each arm multiplies in the row.
  const Step::Row& row = sec.moment_row->as<Step::Row>();
  if (const Step* arms = row.arms.empty() ? nullptr : find_step(f, row.arms)) {
    for (const auto& eq : arms->printed) {
      for (const auto& a : arm_chain(eq, P).names) {
        const ex c = P.coeff(a, 1);
        int which = -1;
        for (std::size_t i = 0; i < sec.plus.size(); ++i)
          if (c.has(sec.plus[i].force)) which = static_cast<int>(i);
        if (which < 0 || c.is_zero()) {
          sec.arm_notes[to_text(a)] = "does not occur in the moment row";
          continue;
        }
        const auto& ct = sec.plus[static_cast<std::size_t>(which)];
        const bool friction = c.has(symbols().mu);
        ex value;
        if (friction) {
          const ex sp = ct.x.coeff(symbols().Sp, 1);
          value = (is_a<numeric>(sp) && ex_to<numeric>(sp).is_negative()) ? -ct.x : ct.x;
        } else {
          value = -ct.z;  // z = −l (mouth) or 0 (tip)
        }
        sec.arms[a] = value;
        sec.arm_notes[to_text(a)] = fmt::format(
            "{} arm of {} ({})", friction ? "friction" : "normal-force", ct.name,
            friction ? "|x|" : "|z|");
      }
    }
  }
  // Convention: which moment sign puts every contact at its model level z.
  const ex Pn = P.subs(sec.arms);
  const ex cM = Pn.coeff(symbols().M, 1);
  if (cM.is_zero()) return sec;
  const ex Q = expand(normal(Pn / cM));
  const auto implied_z = [&](int sign, std::size_t i) {
    const ex c = Q.coeff(sec.plus[i].force, 1);
    return normal(sign * c.subs(symbols().mu == 0) / sec.plus[i].n);
  };
  for (int sign : {+1, -1}) {
    bool ok = true;
    for (std::size_t i = 0; i < sec.plus.size(); ++i)
      if (!is_identically_zero(in_model_terms(implied_z(sign, i) - sec.plus[i].z, f.pegs)))
        ok = false;
    if (ok) {
      sec.physical_sign = sign;
      break;
    }
  }
  // What the row says in the convention the section states.
  const int stated = stated_sign(f, row);
  std::string implied;
  for (std::size_t i = 0; i < sec.plus.size(); ++i)
    implied += fmt::format("{}{} at z = {}", implied.empty() ? "" : ", ", sec.plus[i].name,
                           to_text(in_model_terms(implied_z(stated, i), f.pegs)));
  sec.implied_note = implied;
  return sec;
}

}  // namespace dualpeg::verify
