// The print against its transcription: each step's `latex`, read as printed
// (latex.hpp), must say what its `printed` (GiNaC syntax) says. A difference is
// a transcription error of ours, reported, never mended here.
#include <fmt/format.h>

#include <map>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/latex.hpp"

namespace dualpeg::verify {

namespace {

// Strips "FILE:LINE: LaTeX not readable as printed: " from a reader message.
std::string reason(const std::string& what) {
  const std::string mark = "LaTeX not readable as printed: ";
  const auto at = what.find(mark);
  return at == std::string::npos ? what : what.substr(at + mark.size());
}

void judge(const Step& st, StepResult& res) {
  if (st.kind() == Kind::Claim) {
    res.latex_note = "a claim in words: no equation to read";
    return;
  }
  LatexReading reading;
  try {
    reading = read_latex(st.latex, st.where);
  } catch (const InputError& e) {
    res.latex_note = "not readable as printed: " + reason(e.what()) +
                     (st.unparsed ? "; the reading given is judged" : "");
    return;
  }
  res.latex_read = to_text(reading.equations);
  if (const auto* conv = std::get_if<Step::Convention>(&st.body)) {
    if (reading.moment_arrow == 0) {
      res.latex_note = "no moment arrow printed";
      return;
    }
    res.latex_agrees = reading.moment_arrow == conv->moment_sign;
    res.latex_read = convention_name(reading.moment_arrow);
    if (!*res.latex_agrees)
      res.latex_note = fmt::format("the LaTeX prints {} but the step says {}", res.latex_read,
                                   convention_name(conv->moment_sign));
    return;
  }
  res.latex_agrees = same_equations(reading.equations, st.printed);
  if (!*res.latex_agrees)
    res.latex_note = fmt::format("the LaTeX reads {} but the transcription is {}", res.latex_read,
                                 to_text(st.printed));
  else if (st.unparsed)
    res.latex_note = "marked unparsed, yet the LaTeX reads as the given reading";
}

}  // namespace

void check_transcriptions(const std::vector<SectionFile>& files, CheckReport& report) {
  std::map<std::string, StepResult*> by_id;
  for (auto& r : report.steps) by_id[r.id] = &r;
  for (const auto& f : files)
    for (const auto& st : f.steps)
      if (const auto it = by_id.find(st.id); it != by_id.end()) judge(st, *it->second);
}

}  // namespace dualpeg::verify
