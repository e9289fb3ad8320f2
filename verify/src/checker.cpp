#include "dualpeg/verify/checker.hpp"

#include <fmt/format.h>

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <tuple>
#include <set>

#include "dualpeg/errors.hpp"
#include "slip_search.hpp"
#include "dualpeg/parts.hpp"
#include "dualpeg/wedging.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

const Symbols& S() { return symbols(); }

// An arms chain names arms and one value, in any order: r_b = r_d = Sp/2 - r,
// r_c = Sp/2 - r = r_d (§2.5). The arms are the chain's symbols that occur in
// the moment row `row`; the value is the last element that is not one.
struct ArmChain {
  std::vector<ex> names;
  ex value;
};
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

lst main_vars() {
  const auto& s = S();
  return lst{s.M, s.Fx, s.Fz, s.f[0], s.f[1], s.f[2], s.f[3]};
}

// The paper's terms of a step's print (λ, d, Sp/(4r), r for unequal pegs).
PaperTerms terms_of(const Step& st, const SectionFile& f) {
  return paper_terms_of(st.printed_text, f.pegs == Pegs::Unequal);
}
PaperTerms with_lambda(Pegs pegs = Pegs::Equal) {
  PaperTerms t;
  t.lambda = true;
  t.mean_r = pegs == Pegs::Unequal;
  return t;
}

struct Display {
  std::string text, latex;
  ex value;  // the form shown
};

// lhs = value in the paper's terms: a line as m·Fx/Fz + c, a relation in the
// forces collected in them.
Display show(const ex& lhs, const ex& value, const PaperTerms& t) {
  const auto& s = S();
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

std::string eqs_text(const std::vector<Equation>& eqs) {
  std::string s;
  for (const auto& e : eqs) s += (s.empty() ? "" : ", ") + to_text(e);
  return s;
}
std::string eqs_latex(const std::vector<Equation>& eqs) {
  std::string s;
  for (const auto& e : eqs) s += (s.empty() ? "" : ",\\; ") + to_latex(e);
  return s;
}

std::string conv_symbol(int sign) { return sign > 0 ? "ccw (↶+)" : "cw (↷+)"; }

struct Section {
  const SectionFile* file = nullptr;
  std::vector<SymbolicContact> plus, minus;
  SymbolicLine line_plus, line_minus;
  exmap arms;                       // correct arms
  std::map<std::string, std::string> arm_notes;
  const Step* moment_row = nullptr;
  int physical_sign = 0;            // convention in which the printed row is physical (0: none)
  std::string implied_note;         // what the row implies in the stated convention
};

struct State {
  const Step* step = nullptr;
  const SectionFile* file = nullptr;
  bool holds = false;
  std::vector<Equation> printed, corrected;
  std::vector<std::string> chain;   // failing steps this one descends from (direct)
};

class Checker {
 public:
  Checker(const std::vector<SectionFile>& files, const CheckOptions& options)
      : files_(files), options_(options) {}

  CheckReport run() {
    // A step the algebra cannot judge as written (a premise that divides by
    // zero, an unsolvable system) is the file's problem: InputError at its line.
    for (const auto& f : files_) {
      if (f.contacts.empty()) continue;
      try {
        sections_[f.section] = prepare(f);
      } catch (const dualpeg::InputError&) {
        throw;
      } catch (const std::exception& e) {
        throw InputError(fmt::format("{}:1: section {} cannot be judged: {}", f.path, f.section,
                                     e.what()));
      }
    }
    CheckReport rep;
    for (const auto& f : files_)
      for (const auto& st : f.steps) {
        try {
          rep.steps.push_back(check_step(f, st));
        } catch (const dualpeg::InputError&) {
          throw;
        } catch (const std::exception& e) {
          throw InputError(fmt::format("{}: step '{}' cannot be judged: {}", st.where, st.id,
                                       e.what()));
        }
      }
    return rep;
  }

 private:
  const std::vector<SectionFile>& files_;
  std::map<std::string, Section> sections_;
  std::map<std::string, State> states_;
  CheckOptions options_;
  mutable SlipSearch slips_{[this](const std::string& section) -> const exmap* {
    const auto it = sections_.find(section);
    return it == sections_.end() ? nullptr : &it->second.arms;
  }};

  // The contact model of f's section; a step that needs one in a section the
  // manifest gives none is the folder's error.
  const Section& section_of(const SectionFile& f) const {
    const auto it = sections_.find(f.section);
    if (it == sections_.end())
      throw InputError(fmt::format("{}:1: section {} has no contact set in the manifest "
                                   "(paper.toml [[section]]): its rows, arms, conventions and "
                                   "line definitions need one",
                                   f.path, f.section));
    return it->second;
  }

  static const Step* find_step(const SectionFile& f, const std::string& id) {
    for (const auto& s : f.steps)
      if (s.id == id) return &s;
    return nullptr;
  }

  Section prepare(const SectionFile& f) {
    Section sec;
    sec.file = &f;
    sec.plus = f.contacts;
    sec.minus = f.mirrored;
    sec.line_plus = sliding_line(sec.plus, S().r);
    sec.line_minus = sliding_line(sec.minus, S().r);
    for (const auto& s : f.steps)
      if (s.kind == Kind::Row && s.row == "moment") sec.moment_row = &s;
    if (!sec.moment_row) return sec;
    const ex P = expand(sec.moment_row->printed[0].lhs - sec.moment_row->printed[0].rhs[0]);
    // Arms: the contact and the component each arm multiplies in the row.
    if (!sec.moment_row->arms.empty()) {
      const Step* arms = find_step(f, sec.moment_row->arms);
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
          const bool friction = c.has(S().mu);
          ex value;
          if (friction) {
            const ex sp = ct.x.coeff(S().Sp, 1);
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
    const ex Pn = subs_arms(P, sec);
    const ex cM = Pn.coeff(S().M, 1);
    if (cM.is_zero()) return sec;
    const ex Q = expand(normal(Pn / cM));
    const auto implied_z = [&](int sign, std::size_t i) {
      const ex c = Q.coeff(sec.plus[i].force, 1);
      return normal(sign * c.subs(S().mu == 0) / sec.plus[i].n);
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
    int stated = 1;
    if (sec.moment_row->convention != "ccw") {
      const Step* conv = find_step(f, sec.moment_row->convention);
      if (conv) stated = conv->moment_sign;
    }
    std::string implied;
    for (std::size_t i = 0; i < sec.plus.size(); ++i)
      implied += fmt::format("{}{} at z = {}", implied.empty() ? "" : ", ", sec.plus[i].name,
                             to_text(in_model_terms(implied_z(stated, i), f.pegs)));
    sec.implied_note = implied;
    return sec;
  }

  static ex subs_arms(const ex& e, const Section& sec) { return e.subs(sec.arms); }
  ex model_terms(const ex& e, const SectionFile& f) const {
    const auto it = sections_.find(f.section);
    ex x = it != sections_.end() ? subs_arms(e, it->second) : e;
    return in_model_terms(x, f.pegs);
  }
  bool zero(const ex& e, const SectionFile& f) const {
    return is_identically_zero(model_terms(e, f));
  }

  // ---- premises -----------------------------------------------------------
  struct Premises {
    exmap map;
    std::vector<ex> to_solve;  // expressions = 0
  };
  Premises gather(const Step& st, bool corrected, const std::set<ex, ex_is_less>& keep = {}) const {
    Premises p;
    for (const auto& id : st.rests_on) {
      const State& ps = states_.at(id);
      for (const auto& eq : corrected ? ps.corrected : ps.printed) {
        bool has_unknown = false;
        for (const auto& u : st.solve_for)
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
    for (const auto& eq : st.given) {
      if (is_a<symbol>(eq.lhs)) p.map[eq.lhs] = eq.last();
      else p.to_solve.push_back(eq.lhs - eq.last());
    }
    return p;
  }

  static ex apply(const ex& e, const exmap& m) {
    ex cur = e;
    for (int i = 0; i < 10; ++i) {
      const ex next = cur.subs(m);
      if (next.is_equal(cur)) return cur;
      cur = next;
    }
    return cur;
  }

  // Premise map plus what lsolve gives for the unknowns of equations that
  // are not `NAME = …`.
  exmap solved_map(const Step& st, const Premises& p) const {
    exmap m = p.map;
    if (p.to_solve.empty()) return m;
    std::vector<symbol> unknowns = st.solve_for;
    if (unknowns.empty()) unknowns = {S().M};
    lst eqs, syms;
    for (const auto& e : p.to_solve) eqs.append(apply(e, m) == 0);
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

  // The terms of the premises as printed (to prefer the swap the derivation
  // itself uses, r_c over r_b when both have the value Sp/2 + r).
  std::set<std::string> premise_terms(const Step& st) const {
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

  // The slip that explains a wrong print, in words ("" when none is found
  // or the options say not to look): slip_search.hpp.
  std::string explain(const SectionFile& f, const Step& st, const ex& printed,
                      const std::function<ex(const ex&)>& residual, ex* fixed = nullptr) const {
    if (!options_.explain_failures) return "";
    return slips_.explain(f, st, printed, residual, premise_terms(st), fixed);
  }

  // ---- one step -----------------------------------------------------------
  StepResult check_step(const SectionFile& f, const Step& st) {
    StepResult res;
    res.id = st.id;
    res.section = st.section;
    res.kind = st.kind_text;
    res.where = st.where;
    res.printed_latex = st.latex;
    res.printed_text = st.printed_text;
    res.unparsed = st.unparsed;
    State state;
    state.step = &st;
    state.file = &f;
    state.printed = st.printed;
    state.corrected = st.printed;
    switch (st.kind) {
      case Kind::Row: row(f, st, res, state); break;
      case Kind::Convention: convention(f, st, res); break;
      case Kind::Arms: arms(f, st, res, state); break;
      case Kind::Consequence: consequence(f, st, res, state); break;
      case Kind::Definition: definition(f, st, res, state); break;
      case Kind::Claim: claim(st, res); break;
      case Kind::Approximation: approximation(f, st, res, state); break;
    }
    state.holds = res.holds;
    if (res.holds) state.corrected = st.printed;
    // Inheritance: failing direct premises.
    for (const auto& id : st.rests_on)
      if (!states_.at(id).holds) res.failed_premises.push_back(id);
    if (!res.failed_premises.empty() || (!res.holds && st.kind != Kind::Row &&
                                         st.kind != Kind::Convention && st.kind != Kind::Arms)) {
      std::string from = fmt::format("{}", fmt::join(res.failed_premises, ", "));
      if (res.failed_premises.empty()) {
        if (!res.holds) res.inheritance = "new error";
      } else if (res.holds) {
        res.inheritance = "recovers";
        res.note = append(res.note, "recovers from the error of " + from);
      } else if (st.kind == Kind::Claim ? res.corrected_holds.value_or(false)
                                        : res.follows.value_or(false)) {
        res.inheritance = "inherits";
        res.note = append(res.note, "inherits the error of " + from);
      } else {
        res.inheritance = "new error";
        res.note = append(res.note, "a new error besides that of " + from);
      }
    }
    states_[st.id] = std::move(state);
    return res;
  }

  static std::string append(const std::string& a, const std::string& b) {
    return a.empty() ? b : b.empty() ? a : a + "; " + b;
  }

  void set_derived(StepResult& res, const std::vector<Equation>& eqs) {
    res.derived_text = eqs_text(eqs);
    res.derived_latex = eqs_latex(eqs);
  }

  void row(const SectionFile& f, const Step& st, StepResult& res, State& state) {
    const Section& sec = section_of(f);
    const ex P = st.printed[0].lhs - st.printed[0].rhs[0];
    int stated = 1;
    if (st.row == "moment" && st.convention != "ccw") stated = find_step(f, st.convention)->moment_sign;
    const auto model_row = [&](int sign) {
      const ModelRows rows = model_rows(sec.plus, sign);
      return st.row == "x" ? rows.x : st.row == "z" ? rows.z : rows.moment;
    };
    const auto proportional = [&](const ex& model) {
      const ex ratio = normal(model_terms(P, f) / in_model_terms(model, f.pegs));
      return is_a<numeric>(ratio) && !ratio.is_zero();
    };
    ex model = model_row(stated);
    res.holds = proportional(model);
    if (!res.holds && st.row == "moment" && sec.physical_sign != 0 && sec.physical_sign != stated &&
        proportional(model_row(sec.physical_sign))) {
      res.holds = true;
      model = model_row(sec.physical_sign);
      res.note = fmt::format("the {} row of the model (not a {} row: see {})",
                             conv_symbol(sec.physical_sign), conv_symbol(stated), st.convention);
    }
    const Equation eq{pretty(model, main_vars()), {0}};
    set_derived(res, {eq});
    if (!res.holds) {
      const ex diffr = pretty(model_terms(P, f) - in_model_terms(model, f.pegs), main_vars());
      // The applied load (Fx, Fz or M) has coefficient ±1 in a printed row: the
      // scale between the print and the model row.
      const ex load = st.row == "x" ? ex(S().Fx) : st.row == "z" ? ex(S().Fz) : ex(S().M);
      const ex m_model = in_model_terms(model, f.pegs);
      const ex scale = m_model.coeff(load, 1).is_zero() ? ex(1) : ex(1 / m_model.coeff(load, 1));
      const std::string what = explain(f, st, P, [&](const ex& cand) {
        return cand - expand(cand).coeff(load, 1) * scale * m_model;
      });
      res.what = what;
      res.note = append(what, fmt::format("the model row ({}) is {} = 0; printed - model = {}",
                                          st.row == "moment" ? conv_symbol(stated) : st.row,
                                          to_text(eq.lhs), to_text(diffr)));
      state.corrected = {eq};
    }
  }

  void convention(const SectionFile& f, const Step& st, StepResult& res) {
    const Section& sec = section_of(f);
    res.printed_text = st.moment_sign > 0 ? "ccw" : "cw";
    if (!sec.moment_row || sec.moment_row->convention != st.id) {
      res.holds = false;
      res.note = "no moment row of the section uses this convention";
      return;
    }
    res.holds = sec.physical_sign == st.moment_sign;
    res.derived_text = sec.physical_sign > 0 ? "ccw" : sec.physical_sign < 0 ? "cw" : "none";
    res.derived_latex = sec.physical_sign > 0   ? "\\curvearrowleft +"
                        : sec.physical_sign < 0 ? "\\curvearrowright +"
                                                : "";
    if (res.holds) {
      res.note = fmt::format("read {}, the moment row puts every contact at its site: {}",
                             conv_symbol(st.moment_sign), sec.implied_note);
    } else {
      if (sec.physical_sign)
        res.what = fmt::format("printed {} where {} is meant: read {}, {} puts a mouth contact "
                               "below the tips",
                               conv_symbol(st.moment_sign), conv_symbol(sec.physical_sign),
                               conv_symbol(st.moment_sign), sec.moment_row->id);
      res.note = fmt::format(
          "read {}, the moment row {} puts {} — a mouth contact below the tips (z = +l), no "
          "physical site; it is a {} row",
          conv_symbol(st.moment_sign), sec.moment_row->id, sec.implied_note,
          sec.physical_sign ? conv_symbol(sec.physical_sign) : "no-convention");
    }
  }

  void arms(const SectionFile& f, const Step& st, StepResult& res, State& state) {
    const Section& sec = section_of(f);
    res.holds = true;
    std::vector<Equation> correct;
    std::string notes;
    for (const auto& eq : st.printed) {
      const auto [names, value] = arm_chain(eq, sec.moment_row ? sec.moment_row->printed[0].lhs : ex(0));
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

  void consequence(const SectionFile& f, const Step& st, StepResult& res, State& state) {
    const PaperTerms pt = terms_of(st, f);
    const auto residuals = [&](bool corrected) {
      const exmap m = solved_map(st, gather(st, corrected));
      bool ok = true;
      ex first_bad = 0;
      for (const auto& eq : st.printed)
        for (const auto& r : eq.rhs) {
          const ex d = model_terms(apply(eq.lhs - r, m), f);
          if (!is_identically_zero(d)) {
            if (ok) first_bad = d;
            ok = false;
          }
        }
      return std::pair{ok, first_bad};
    };
    const auto [holds, bad] = residuals(true);
    // Printed premises that cannot be solved (an inconsistent row) do not give the step.
    bool follows = false;
    try {
      follows = residuals(false).first;
    } catch (const dualpeg::InputError&) {
      follows = false;
    }
    res.holds = holds;
    res.follows = follows;
    // The correct form: each lhs from the corrected premises, keeping the arms
    // and the names the print uses.
    std::set<ex, ex_is_less> keep;
    for (const auto& a : S().arm) keep.insert(a);
    for (const auto& name : {S().A, S().B, S().lambda, S().d})
      if (st.printed_text.find(to_text(name)) != std::string::npos &&
          !(name.is_equal(S().d) && st.printed_text.find("d") == std::string::npos))
        keep.insert(name);
    const exmap shown = solved_map(st, gather(st, true, keep));
    std::vector<Equation> correct;
    std::string dt, dl;
    for (const auto& eq : st.printed) {
      ex v = apply(eq.lhs, shown);
      if (v.is_equal(eq.lhs)) v = eq.last();  // not given by the premises: the print's own value
      if (!holds && v.is_equal(eq.last())) v = apply(eq.lhs, solved_map(st, gather(st, true)));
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
      const exmap m = solved_map(st, gather(st, true));
      for (const auto& eq : st.printed) {
        for (const auto& r : eq.rhs)
          if (!zero(apply(eq.lhs - r, m), f)) {
            ex fixed;
            what = explain(
                f, st, r, [&, lhs = eq.lhs](const ex& cand) { return apply(lhs - cand, m); },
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
    if (st.unparsed) judge_readings(f, st, res);
  }

  void judge_readings(const SectionFile& f, const Step& st, StepResult& res) {
    std::string s = fmt::format("printed without a readable operator; checked reading: {}",
                                st.printed_text);
    for (std::size_t i = 0; i < st.others.size(); ++i) {
      Step alt = st;
      alt.printed = st.others[i];
      const exmap m = solved_map(alt, gather(alt, true));
      bool ok = true;
      for (const auto& eq : alt.printed)
        for (const auto& r : eq.rhs)
          if (!zero(apply(eq.lhs - r, m), f)) ok = false;
      s += fmt::format("; the reading {} {}", st.other_readings[i], ok ? "holds too" : "is wrong");
    }
    res.note = append(s, res.note);
  }

  // M(Fx, Fz) on a line given by premise equations (or the model).
  ex premise_moment(const Step& st, bool corrected) const {
    Step s = st;
    s.solve_for = {S().M};
    const exmap m = solved_map(s, gather(s, corrected));
    return apply(S().M, m);
  }

  ex meaning_value(const SectionFile& f, const Step& st, const ex& M) const {
    const auto& s = S();
    if (st.meaning == "coefficient") {
      const symbol u("u"), v("v");
      const ex sol = lsolve(lst{st.of == u, st.other == v}, lst{s.Fx, s.Fz});
      const ex Muv = expand(normal(model_terms(M, f).subs(sol)));
      return st.sign * normal(Muv.coeff(u, 1));
    }
    const ex Y = normal(model_terms(M, f).subs(s.Fx == s.X * s.Fz) / (s.r * s.Fz));
    const ex y = f.pegs == Pegs::Unequal ? in_model_terms(Y, f.pegs) : Y;
    const ex m = normal(diff(y, s.X)), c = normal(y.subs(s.X == 0));
    if (st.meaning == "value") return st.sign * normal(m * st.at + c);
    if (st.meaning == "intercept") return st.sign * c;
    if (st.meaning == "slope") return st.sign * m;
    if (st.meaning == "x-crossing") return st.sign * normal(-c / m);
    throw SolverError("meaning " + st.meaning);
  }

  void definition(const SectionFile& f, const Step& st, StepResult& res, State& state) {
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
      gap_definition(st, res, state);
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
        const auto& s = S();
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
      const Section& sec = section_of(f);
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
    const Section& sec = section_of(f);
    const ex correct = meaning_value(
        f, st, (st.minus_tilt ? sec.line_minus : sec.line_plus).moment(S().r));
    ex printed_m = 0;
    bool printed_ok = true;
    try {
      printed_m = premise_moment(st, false);
    } catch (const dualpeg::InputError&) {
      printed_ok = false;
    }
    // The other tilt of a printed "+" line: its point reflection, M'(Fx, Fz) = -M(-Fx, Fz).
    if (st.minus_tilt) printed_m = -printed_m.subs(S().Fx == -S().Fx);
    res.holds = zero(eq.last() - correct, f);
    res.follows = printed_ok && zero(eq.last() - meaning_value(f, st, printed_m), f);
    const Display d = show(eq.lhs, correct, pt);
    res.derived_text = d.text;
    res.derived_latex = d.latex;
    if (!res.holds) {
      state.corrected = {{eq.lhs, {correct}}};
      const std::string what = explain(f, st, eq.last(), [&](const ex& cand) { return cand - correct; });
      res.what = what;
      res.note = append(what, fmt::format("{} = {} of the model line; printed - correct = {}",
                                          to_text(eq.lhs), describe_meaning(st),
                                          to_text(readable(model_terms(eq.last() - correct, f), pt))));
    } else {
      res.note = describe_meaning(st) + " of the model line";
    }
  }

  // The exact signed gap of a site (parts.hpp), written in x0, l, theta, R1,
  // R2, r1, r2, Sh, Sp, against lib's site_state at random poses.
  void gap_definition(const Step& st, StepResult& res, State& state) {
    const Equation& eq = st.printed[0];
    const Site site = parse_site(st.site);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> U(0, 1);
    const auto sym = [](const char* name) -> ex {
      const auto it = symbol_table().find(name);
      return it == symbol_table().end() ? ex(0) : it->second;
    };
    double worst = 0;
    bool numeric_value = true;
    for (int i = 0; i < 24 && numeric_value; ++i) {
      Geometry g;
      g.mu = 0.2;
      g.r1 = 0.5 + 4 * U(rng);
      g.r2 = 0.5 + 4 * U(rng);
      g.sp = g.r1 + g.r2 + 1 + 10 * U(rng);
      g.sh = g.sp + 0.2 * (U(rng) - 0.5);
      const Holes h{g.r1 + 0.01 + 0.5 * U(rng), g.r2 + 0.01 + 0.5 * U(rng)};
      const Pose pose{0.4 * (U(rng) - 0.5), 0.5 + 10 * U(rng), 0.6 * (U(rng) - 0.5)};
      exmap at;
      const std::pair<const char*, double> values[] = {
          {"x0", pose.x0}, {"l", pose.l},  {"theta", pose.theta}, {"R1", h.R1}, {"R2", h.R2},
          {"r1", g.r1},    {"r2", g.r2},   {"Sh", g.sh},          {"Sp", g.sp}};
      for (const auto& [name, v] : values)
        if (const ex x = sym(name); !x.is_zero()) at[x] = v;
      const ex v = evalf(eq.last().subs(at));
      if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real()) {
        numeric_value = false;
        break;
      }
      const double lib = site_state(g, h, pose, site).gap;
      worst = std::max(worst, std::abs(ex_to<numeric>(v).to_double() - lib) / (1 + g.sp));
    }
    res.holds = numeric_value && worst <= 1e-12;
    res.follows = res.holds;
    set_derived(res, {eq});
    if (!numeric_value)
      res.note = fmt::format("the gap of {} must be written in x0, l, theta, R1, R2, r1, r2, Sh, "
                             "Sp only",
                             st.site);
    else
      res.note = fmt::format("against lib's exact gap of {} (parts.hpp) at 24 random poses: "
                             "largest difference {:.1e}·(1 + Sp){}",
                             st.site, worst, res.holds ? "" : ": NOT this site's gap");
    if (!res.holds) state.corrected = {};
  }

  static std::string describe_meaning(const Step& st) {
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

  // ---- approximations -----------------------------------------------------
  // NAME = form, NAME defined exactly by its premise: exact − form must vanish
  // to the step's order in its variable (GiNaC series at variable = 0).
  static ex truncated(const ex& e, const symbol& v, int order) {
    return normal(series_to_poly(e.series(v == 0, order + 1)));
  }
  void approximation(const SectionFile& f, const Step& st, StepResult& res, State& state) {
    const Equation& eq = st.printed[0];
    const auto exact_of = [&](bool corrected) {
      const ex e = apply(eq.lhs, gather(st, corrected).map);
      if (e.is_equal(eq.lhs))
        throw InputError(fmt::format("{}: step '{}': its premise {} does not define {}", st.where,
                                     st.id, st.rests_on[0], to_text(eq.lhs)));
      return e;
    };
    const ex exact = exact_of(true);
    const auto holds_for = [&](const ex& x) {
      return zero(truncated(x - eq.last(), st.variable, st.order), f);
    };
    res.holds = holds_for(exact);
    res.follows = holds_for(exact_of(false));
    const ex correct = expand(truncated(exact, st.variable, st.order));
    const Equation shown{eq.lhs, {collect(correct, lst{st.variable}, true)}};
    set_derived(res, {shown});
    const std::string order_words =
        fmt::format("exact - form = O({}^{})", to_text(st.variable), st.order + 1);
    if (res.holds) {
      res.note = fmt::format("{} ({} of {} at {} = 0)", order_words,
                             st.order == 1 ? "first-order series" : "series", st.rests_on[0],
                             to_text(st.variable));
      return;
    }
    state.corrected = {{eq.lhs, {correct}}};
    // A form that is a polynomial of the order is right exactly when it
    // equals the truncated series: the residual of the slip search.
    const std::string what =
        explain(f, st, eq.last(), [&](const ex& cand) { return expand(cand - correct); });
    res.what = what;
    res.note = append(what, fmt::format("to order {} in {}: printed - series = {}", st.order,
                                        to_text(st.variable),
                                        to_text(expand(truncated(eq.last() - exact, st.variable,
                                                                 st.order)))));
  }

  // ---- claims -------------------------------------------------------------
  const Section& section_of(const Step& st, const std::string& name) const {
    const auto it = sections_.find(name);
    if (it == sections_.end())
      throw InputError(fmt::format("{}: step '{}': no derivation of section {}", st.where, st.id,
                                   name));
    return it->second;
  }
  static std::pair<std::string, symbol> split_on(const std::string& o) {
    // "2.4:k": the section and the parameter (any declared name).
    const auto c = o.rfind(':');
    return {o.substr(0, c), ex_to<symbol>(symbol_table().at(o.substr(c + 1)))};
  }

  // Sign of e on the valid geometries (μ, l, r… > 0, Sp ≥ r1 + r2, k, q ≥ 0):
  // −1/+1 when every coefficient of numerator and denominator (in positive
  // variables) has one sign, 0 when this test cannot decide.
  static int proved_sign(const ex& e, Pegs pegs) {
    const auto& s = S();
    const symbol gap("s");
    ex x = in_model_terms(e, pegs);
    x = normal(x.subs(s.Sp == (pegs == Pegs::Equal ? 2 * s.r : s.r1 + s.r2) + gap));
    const auto poly_sign = [&](const ex& p) {
      const ex ex_p = expand(p);
      int sg = 0;
      const auto term_sign = [&](const ex& t) {
        ex c = t;
        for (const auto& v : lst{s.mu, s.l, s.r, s.r1, s.r2, gap, s.k, s.q})
          c = c.subs(v == 1);  // a monomial's numeric coefficient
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

  // ---- claims decided on samples (least, wedging) ---------------------------
  // A condition (strict inequalities, all > 0) against a truth computed another
  // way, on random points of the domain: a point where they differ is a
  // counterexample; agreement on every point is evidence, not proof.
  struct Sampled {
    bool holds = false;
    std::string derived, note;
  };
  static constexpr int kClaimSamples = 400;

  static exmap given_map(const Step& st) {
    exmap m;
    for (const auto& eq : st.given) m[eq.lhs] = eq.last();
    return m;
  }
  static void collect_symbols(const ex& e, std::set<ex, ex_is_less>& out) {
    for (const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (is_a<symbol>(*it)) out.insert(*it);
  }
  // The symbols in name order (a set of ex is in hash order, not the same
  // from run to run): the samples' coordinates.
  static std::vector<symbol> by_name(const std::set<ex, ex_is_less>& names) {
    std::vector<symbol> vars;
    for (const auto& n : names) vars.push_back(ex_to<symbol>(n));
    std::sort(vars.begin(), vars.end(),
              [](const symbol& a, const symbol& b) { return a.get_name() < b.get_name(); });
    return vars;
  }
  static std::string point_text(const std::vector<symbol>& vars, const std::vector<double>& x) {
    std::string out;
    for (std::size_t i = 0; i < vars.size(); ++i)
      out += fmt::format("{}{} = {:.4g}", i ? ", " : "", vars[i].get_name(), x[i]);
    return out;
  }
  static std::string condition_text(const Step& st) {
    std::string out;
    for (const auto& c : st.condition) out += (out.empty() ? "" : " and ") + to_text(c) + " > 0";
    return out;
  }

  // Draws points of the domain (each symbol uniform in (0, scale)) and
  // compares the condition with `truth`; `truth` returns nullopt on a tie.
  template <class Truth>
  static Sampled sample_claim(const Step& st, std::vector<symbol> vars, double scale,
                              const Truth& truth) {
    const exmap g = given_map(st);
    std::vector<Compiled> cond, dom;
    for (const auto& c : st.condition) cond.emplace_back(expand(c.subs(g)), vars);
    for (const auto& d : st.domain) dom.emplace_back(expand(d.subs(g)), vars);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(0, scale);
    std::vector<double> x(vars.size());
    int accepted = 0, both = 0, neither = 0;
    for (int draw = 0; draw < 50 * kClaimSamples && accepted < kClaimSamples; ++draw) {
      for (auto& v : x) v = U(rng);
      bool inside = true;
      for (const auto& d : dom) inside = inside && d(x.data()) > 0;
      if (!inside) continue;
      bool says = true, tie = false;
      for (const auto& c : cond) {
        const double v = c(x.data());
        tie = tie || std::abs(v) < 1e-9 * scale;
        says = says && v > 0;
      }
      const std::optional<bool> is = truth(x);
      if (tie || !is) continue;
      ++accepted;
      if (says != *is)
        return {false, "",
                fmt::format("counterexample: at {} the condition says {} but it is {}",
                            point_text(vars, x), says ? "yes" : "no", *is ? "so" : "not so")};
      (says ? both : neither) += 1;
    }
    if (accepted < kClaimSamples / 4)
      throw InputError(fmt::format("{}: step '{}': its domain gave {} usable samples of {} "
                                   "(widen it)",
                                   st.where, st.id, accepted, kClaimSamples));
    return {true, "",
            fmt::format("agrees on {} random points of the domain ({} where it holds, {} where "
                        "not){}",
                        accepted, both, neither,
                        st.given.empty() ? "" : ", given " + st.given_text)};
  }

  // "least": the first state's room (θ·l at which it is reached) is the least.
  Sampled least_room(const Step& st, bool corrected) const {
    const exmap g = given_map(st);
    std::vector<ex> rooms;
    std::set<ex, ex_is_less> names;
    for (const auto& id : st.states) {
      const State& ps = states_.at(id);
      const auto& eqs = corrected ? ps.corrected : ps.printed;
      rooms.push_back(expand(eqs.at(0).last().subs(g)));
      collect_symbols(rooms.back(), names);
    }
    for (const auto& c : st.condition) collect_symbols(c.subs(g), names);
    for (const auto& d : st.domain) collect_symbols(d.subs(g), names);
    const std::vector<symbol> vars = by_name(names);
    std::vector<Compiled> room;
    for (const auto& r : rooms) room.emplace_back(r, vars);
    Sampled out = sample_claim(st, vars, 1.0, [&](const std::vector<double>& x) {
      const double first = room[0](x.data());
      bool least = true;
      for (std::size_t j = 1; j < room.size(); ++j) {
        const double other = room[j](x.data());
        if (std::abs(other - first) < 1e-9) return std::optional<bool>{};
        least = least && first < other;
      }
      return std::optional<bool>{least};
    });
    std::string rooms_text;
    for (std::size_t j = 0; j < rooms.size(); ++j)
      rooms_text += fmt::format("{}{}: {}", j ? ", " : "", st.states[j], to_text(rooms[j]));
    out.derived = fmt::format("{} is reached first (least room theta*l) exactly when {}; rooms "
                              "{}",
                              st.states[0], condition_text(st), rooms_text);
    return out;
  }

  // "wedging": lib's exact wedging test (wedging.hpp, an LP over the cone
  // edges) on the section's contact set, against the condition.
  Sampled wedging(const Step& st) const {
    const Section& sec = section_of(st, st.sections[0]);
    const Pegs pegs = sec.file->pegs;
    const exmap g = given_map(st);
    std::set<ex, ex_is_less> names{S().mu};
    struct Placed {
      ex x, z, n;
    };
    std::vector<Placed> placed;
    for (const auto& c : sec.plus) {
      placed.push_back({in_model_terms(c.x.subs(g), pegs), in_model_terms(c.z.subs(g), pegs),
                        in_model_terms(c.n, pegs)});
      for (const ex& e : {placed.back().x, placed.back().z, placed.back().n})
        collect_symbols(e, names);
    }
    Step model_step = st;  // the condition and domain in model terms (d = 2r …)
    for (auto& c : model_step.condition) c = in_model_terms(c.subs(g), pegs);
    for (auto& d : model_step.domain) d = in_model_terms(d.subs(g), pegs);
    for (const auto& c : model_step.condition) collect_symbols(c, names);
    for (const auto& d : model_step.domain) collect_symbols(d, names);
    const std::vector<symbol> vars = by_name(names);
    std::size_t mu_index = 0;
    for (std::size_t i = 0; i < vars.size(); ++i)
      if (vars[i].is_equal(S().mu)) mu_index = i;
    std::vector<std::array<Compiled, 3>> at;
    for (const auto& p : placed)
      at.push_back({Compiled(p.x, vars), Compiled(p.z, vars), Compiled(p.n, vars)});
    Sampled out = sample_claim(model_step, vars, 5.0, [&](const std::vector<double>& x) {
      std::vector<FrictionContact> cs;
      for (std::size_t i = 0; i < at.size(); ++i)
        cs.push_back({sec.plus[i].name,
                      {at[i][0](x.data()), at[i][1](x.data())},
                      Eigen::Vector2d(at[i][2](x.data()), 0).normalized(),
                      x[mu_index]});
      return std::optional<bool>{wedging_test(cs).possible};
    });
    out.derived = fmt::format("the contacts of {} wedge (lib's wedging LP) exactly when {}",
                              st.sections[0], condition_text(model_step));
    return out;
  }

  void claim(const Step& st, StepResult& res) {
    res.printed_latex = st.text;
    res.printed_text = st.text;
    const auto& s = S();
    std::string derived, note;
    bool ok = true;
    if (st.claim == "least" || st.claim == "wedging") {
      const auto judged = st.claim == "least" ? least_room(st, false) : wedging(st);
      res.holds = judged.holds;
      res.corrected_holds = st.claim == "least" ? least_room(st, true).holds : judged.holds;
      res.derived_text = judged.derived;
      res.derived_latex = judged.derived;
      res.note = judged.note;
      return;
    }
    if (st.claim == "slope-depends" || st.claim == "shrinks" || st.claim == "cone") {
      for (const auto& o : st.on) {
        const auto [name, p] = split_on(o);
        const Section& sec = section_of(st, name);
        const Pegs pegs = sec.file->pegs;
        const SymbolicLine& L = sec.line_plus;
        if (st.claim == "slope-depends") {
          const ex dm = in_model_terms(diff(L.m, p), pegs);
          const bool dep = !is_identically_zero(dm);
          ok = ok && dep;
          derived = append(derived, fmt::format("{}: dm/d{} = {}", name, to_text(p),
                                                to_text(readable(dm, {}))));
        } else if (st.claim == "shrinks") {
          // Both tilt lines over |X| <= 1/mu: area = (2/mu)(c+ - c-) while c+ > c-.
          const ex area = 2 / s.mu * (sec.line_plus.c - sec.line_minus.c);
          const ex da = in_model_terms(diff(area, p), pegs);
          const int sg = proved_sign(da, pegs);
          ok = ok && sg < 0;
          derived = append(derived, fmt::format("{}: d(area)/d{} = {} ({})", name, to_text(p),
                                                to_text(readable(da, {})),
                                                sg < 0   ? "< 0 on all valid geometries"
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
      note = st.claim == "shrinks" ? "area of the slide region between the two tilt lines, "
                                     "(2/mu)(c+ - c-), while it is not empty"
                                   : "";
    } else if (st.claim == "constant-slope") {
      for (const auto& name : st.sections) {
        const Section& sec = section_of(st, name);
        const Pegs pegs = sec.file->pegs;
        const SymbolicLine& L = sec.line_plus;
        // The slope is constant when no parameter of the contacts' ties
        // (the load split k, q … of the section) occurs in it.
        bool constant = true;
        for (const auto& c : sec.plus)
          for (const_preorder_iterator it = c.ratio.preorder_begin(); it != c.ratio.preorder_end(); ++it)
            if (is_a<symbol>(*it) && L.m.has(*it)) constant = false;
        const bool parallel =
            is_identically_zero(in_model_terms(L.m - sec.line_minus.m, pegs));
        ok = ok && constant && parallel;
        derived = append(derived, fmt::format("{}: m = {} for both tilts{}", name,
                                              to_text(readable(L.m, with_lambda(pegs))),
                                              constant && parallel ? "" : " (NOT)"));
      }
    } else if (st.claim == "homogeneous") {
      const symbol t("t");
      for (const auto& name : st.sections) {
        const Section& sec = section_of(st, name);
        for (const SymbolicLine* L : {&sec.line_plus, &sec.line_minus}) {
          const ex R = L->vertical ? ex(s.Fx - L->x * s.Fz) : ex(s.M - L->moment(s.r));
          const ex Rt = R.subs(lst{s.Fx == t * s.Fx, s.Fz == t * s.Fz, s.M == t * s.M});
          ok = ok && is_identically_zero(Rt - t * R);
        }
      }
      derived = ok ? "each line's relation in (Fx, Fz, M) is homogeneous of degree 1: the point "
                     "(Fx/Fz, M/(r Fz)) alone decides"
                   : "a line is not homogeneous in the wrench";
    } else if (st.claim == "apex") {
      const Section& sec = section_of(st, st.sections[0]);
      const Pegs pegs = sec.file->pegs;
      const auto apexes = [&]() {
        std::vector<std::pair<ex, ex>> out;
        for (const SymbolicLine* L : {&sec.line_plus, &sec.line_minus})
          for (const auto& fan : st.fans) {
            const symbol p = ex_to<symbol>(symbol_table().at(fan));
            const ex x0 = normal(-diff(L->c, p) / diff(L->m, p));
            out.emplace_back(in_model_terms(x0, pegs), in_model_terms(L->m * x0 + L->c, pegs));
          }
        return out;
      }();
      const auto judge = [&](bool corrected) {
        exmap names;
        for (const auto& id : st.rests_on)
          for (const auto& eq : corrected ? states_.at(id).corrected : states_.at(id).printed)
            if (is_a<symbol>(eq.lhs)) names[eq.lhs] = eq.last();
        bool all = true;
        std::string which;
        for (std::size_t i = 0; i < st.points.size(); ++i) {
          const ex px = in_model_terms(st.points[i].first.subs(names), pegs);
          const ex py = in_model_terms(st.points[i].second.subs(names), pegs);
          bool hit = false;
          for (const auto& [ax, ay] : apexes)
            if (is_identically_zero(px - ax) && is_identically_zero(py - ay)) hit = true;
          all = all && hit;
          if (!hit) which = append(which, st.point_text[i]);
        }
        return std::pair{all, which};
      };
      const auto [printed_ok, missed] = judge(false);
      const auto [corrected_ok, missed_c] = judge(true);
      ok = printed_ok;
      res.corrected_holds = corrected_ok;
      for (std::size_t i = 0; i < apexes.size(); ++i)
        derived = append(derived, fmt::format("{} tilt, fan in {}: apex ({}, {})",
                                              i < st.fans.size() ? "+" : "-",
                                              st.fans[i % st.fans.size()],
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
};

}  // namespace

SymbolicLine model_line(const SectionFile& f, bool minus) {
  if (f.contacts.empty())
    throw InputError(fmt::format("{}:1: section {} has no contact set in the manifest", f.path,
                                 f.section));
  return sliding_line(minus ? f.mirrored : f.contacts, symbols().r);
}

CheckReport check(const std::vector<SectionFile>& files, const CheckOptions& options) {
  CheckReport rep = Checker(files, options).run();
  check_transcriptions(files, rep);
  return rep;
}

std::vector<SectionSummary> CheckReport::summary() const {
  std::vector<SectionSummary> out;
  for (const auto& r : steps) {
    if (out.empty() || out.back().section != r.section) out.push_back(SectionSummary{r.section, "", 0, 0, 0, {}});
    auto& s = out.back();
    ++s.steps;
    if (r.holds) ++s.hold;
    else {
      ++s.fail;
      s.failing.push_back(&r);
    }
  }
  return out;
}

LatexSummary CheckReport::latex() const {
  LatexSummary out;
  for (const auto& r : steps) {
    if (r.latex_agrees) {
      if (*r.latex_agrees) ++out.agree;
      else {
        ++out.disagree;
        out.disagreeing.push_back(&r);
      }
    } else if (r.kind == "claim") {
      ++out.no_latex;
    } else {
      ++out.unreadable;
      out.unreadable_steps.push_back(&r);
    }
  }
  return out;
}

const StepResult* CheckReport::find(const std::string& id) const {
  for (const auto& r : steps)
    if (r.id == id) return &r;
  return nullptr;
}

}  // namespace dualpeg::verify
