// The judges' shared context: the prepared sections, the verdicts so far,
// and the premises of a step gathered (and solved) from them.
#include <fmt/format.h>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

Context::Context(const std::vector<SectionFile>& files, const CheckOptions& options)
    : options_(options), slips_([this](const std::string& section) -> const exmap* {
        const auto it = sections_.find(section);
        return it == sections_.end() ? nullptr : &it->second.arms;
      }) {
  // A section the algebra cannot prepare is the file's problem: InputError.
  for (const auto& f : files) {
    if (f.contacts.empty()) continue;
    try {
      sections_[f.section] = prepare_section(f);
    } catch (const dualpeg::InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(fmt::format("{}:1: section {} cannot be judged: {}", f.path, f.section,
                                   e.what()));
    }
  }
}

// A step that needs a contact model in a section the manifest gives none is
// the folder's error.
const Section& Context::section_of(const SectionFile& f) const {
  const auto it = sections_.find(f.section);
  if (it == sections_.end())
    throw InputError(fmt::format("{}:1: section {} has no contact set in the manifest "
                                 "(paper.toml [[section]]): its rows, arms, conventions and "
                                 "line definitions need one",
                                 f.path, f.section));
  return it->second;
}

const Section& Context::section_of(const Step& st, const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end())
    throw InputError(fmt::format("{}: step '{}': no derivation of section {}", st.where, st.id,
                                 name));
  return it->second;
}

ex Context::model_terms(const ex& e, const SectionFile& f) const {
  const auto it = sections_.find(f.section);
  const ex x = it != sections_.end() ? e.subs(it->second.arms) : e;
  return in_model_terms(x, f.pegs);
}

bool Context::zero(const ex& e, const SectionFile& f) const {
  return is_identically_zero(model_terms(e, f));
}

// ---- premises ---------------------------------------------------------------

Premises Context::gather(const Step& st, bool corrected, const std::vector<symbol>& unknowns,
                         const std::set<ex, ex_is_less>& keep) const {
  Premises p;
  p.unknowns = unknowns;
  for (const auto& id : st.rests_on) {
    const State& ps = states_.at(id);
    for (const auto& eq : corrected ? ps.corrected : ps.printed) {
      bool has_unknown = false;
      for (const auto& u : unknowns)
        if (eq.lhs.has(u) || eq.last().has(u)) has_unknown = true;
      if (is_a<symbol>(eq.lhs) && !has_unknown) {
        // Every name of a chain gets its value: r_c = Sp/2 - r = r_d binds
        // r_c and r_d to Sp/2 - r (arm_chain with every symbol a name).
        ex symbols_of_chain = 0;
        for (const ex& e : eq.rhs)
          if (is_a<symbol>(e)) symbols_of_chain += e;
        const ArmChain chain = arm_chain(eq, symbols_of_chain);
        for (const auto& n : chain.names)
          if (!keep.contains(n)) p.map[n] = chain.value;
      } else {
        p.to_solve.push_back(eq.lhs - eq.last());
      }
    }
  }
  // The step's own hypotheses (a contact state: g1 = 0, g2 = 0) bind first.
  if (const auto* c = std::get_if<Step::Consequence>(&st.body))
    for (const auto& eq : c->given.equations) {
      if (is_a<symbol>(eq.lhs)) p.map[eq.lhs] = eq.last();
      else p.to_solve.push_back(eq.lhs - eq.last());
    }
  return p;
}

ex substituted(const ex& e, const exmap& m) {
  ex cur = e;
  for (int i = 0; i < 10; ++i) {
    const ex next = cur.subs(m);
    if (next.is_equal(cur)) return cur;
    cur = next;
  }
  return cur;
}

exmap Context::solved_map(const Step& st, const Premises& p) const {
  exmap m = p.map;
  if (p.to_solve.empty()) return m;
  std::vector<symbol> unknowns = p.unknowns;
  if (unknowns.empty()) unknowns = {symbols().M};
  lst eqs, syms;
  for (const auto& e : p.to_solve) eqs.append(substituted(e, m) == 0);
  for (const auto& u : unknowns) syms.append(u);
  ex sol;
  try {
    sol = lsolve(eqs, syms);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: step '{}': cannot solve its premises for {}: {}", st.where,
                                 st.id, to_text(syms), e.what()));
  }
  if (sol.nops() != syms.nops())
    throw InputError(fmt::format("{}: step '{}': its premises do not determine {} (give "
                                 "solve_for the unknowns they fix)",
                                 st.where, st.id, to_text(syms)));
  for (const auto& rel : sol) m[rel.lhs()] = rel.rhs();
  return m;
}

ex Context::premise_moment(const Step& st, bool corrected) const {
  const symbol& M = symbols().M;
  return substituted(M, solved_map(st, gather(st, corrected, {M})));
}

std::set<std::string> Context::premise_terms(const Step& st) const {
  std::set<std::string> out;
  for (const auto& id : st.rests_on)
    for (const auto& eq : states_.at(id).printed)
      for (const auto& r : eq.rhs) {
        const ex x = expand(eq.lhs - r);
        for (std::size_t i = 0; i < (is_a<add>(x) ? x.nops() : 1); ++i) {
          const ex t = is_a<add>(x) ? x.op(i) : x;
          out.insert(to_text(t));
          out.insert(to_text(-t));
        }
      }
  return out;
}

std::string Context::explain(const SectionFile& f, const Step& st, const ex& printed,
                             const std::function<ex(const ex&)>& residual, ex* fixed) const {
  if (!options_.explain_failures) return "";
  return slips_.explain(f, st, printed, residual, premise_terms(st), fixed);
}

}  // namespace dualpeg::verify
