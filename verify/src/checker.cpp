// The checker's engine: walks the steps in order, hands each to the judge of
// its kind (judge/, one file per kind) and marks what a failing premise
// does to the steps that rest on it (inherits, recovers, a new error).
#include "dualpeg/verify/checker.hpp"

#include <fmt/format.h>

#include <ostream>
#include <variant>

#include "dualpeg/errors.hpp"
#include "judge/judge.hpp"

namespace dualpeg::verify {

namespace {

// What the failing direct premises of st do to it: it inherits their error
// (follows from them as printed), recovers (holds all the same), or makes a
// new one. A row, convention or arms step rests on nothing.
void mark_inheritance(const Context& cx, const Step& st, StepResult& res) {
  for (const auto& id : st.rests_on)
    if (!cx.state(id).holds) res.failed_premises.push_back(id);
  const Kind kind = st.kind();
  if (res.failed_premises.empty() &&
      (res.holds || kind == Kind::Row || kind == Kind::Convention || kind == Kind::Arms))
    return;
  const std::string from = fmt::format("{}", fmt::join(res.failed_premises, ", "));
  if (res.failed_premises.empty()) {
    res.inheritance = Inheritance::NewError;
  } else if (res.holds) {
    res.inheritance = Inheritance::Recovers;
    res.note = append(res.note, "recovers from the error of " + from);
  } else if (kind == Kind::Claim ? res.corrected_holds.value_or(false)
                                 : res.follows.value_or(false)) {
    res.inheritance = Inheritance::Inherits;
    res.note = append(res.note, "inherits the error of " + from);
  } else {
    res.inheritance = Inheritance::NewError;
    res.note = append(res.note, "a new error besides that of " + from);
  }
}

StepResult check_step(Context& cx, const SectionFile& f, const Step& st) {
  StepResult res;
  res.id = st.id;
  res.section = st.section;
  res.kind = st.kind();
  res.where = st.where;
  res.printed_latex = st.latex;
  res.printed_text = st.printed_text;
  res.unparsed = st.unparsed;
  State state = State::of(f, st);
  // The judge of st's kind (judge.hpp), on the shared context.
  std::visit([&](const auto& kind) { judge(cx, f, st, kind, res, state); }, st.body);
  state.holds = res.holds;
  if (res.holds) state.corrected = st.printed;
  mark_inheritance(cx, st, res);
  cx.record(st.id, std::move(state));
  return res;
}

}  // namespace

std::string_view inheritance_name(Inheritance i) {
  switch (i) {
    case Inheritance::None: return "";
    case Inheritance::Inherits: return "inherits";
    case Inheritance::Recovers: return "recovers";
    case Inheritance::NewError: return "new error";
  }
  return "?";
}
bool operator==(Inheritance i, std::string_view name) { return inheritance_name(i) == name; }
std::ostream& operator<<(std::ostream& os, Inheritance i) {
  return os << '"' << inheritance_name(i) << '"';
}

SymbolicLine model_line(const SectionFile& f, bool minus) {
  if (f.contacts.empty())
    throw InputError(fmt::format("{}:1: section {} has no contact set in the manifest", f.path,
                                 f.section));
  return sliding_line(minus ? f.mirrored : f.contacts, symbols().r);
}

CheckReport check(const std::vector<SectionFile>& files, const CheckOptions& options) {
  Context cx(files, options);
  CheckReport rep;
  // A step the algebra cannot judge as written (a premise that divides by
  // zero, an unsolvable system) is the file's problem: InputError at its line.
  for (const auto& f : files)
    for (const auto& st : f.steps) {
      try {
        rep.steps.push_back(check_step(cx, f, st));
      } catch (const dualpeg::InputError&) {
        throw;
      } catch (const std::exception& e) {
        throw InputError(fmt::format("{}: step '{}' cannot be judged: {}", st.where, st.id,
                                     e.what()));
      }
    }
  check_transcriptions(files, rep);
  return rep;
}

std::vector<SectionSummary> CheckReport::summary() const {
  std::vector<SectionSummary> out;
  for (const auto& r : steps) {
    if (out.empty() || out.back().section != r.section)
      out.push_back(SectionSummary{r.section, "", 0, 0, 0, {}});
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
    } else if (r.kind == Kind::Claim) {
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
