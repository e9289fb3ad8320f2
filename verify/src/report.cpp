#include "dualpeg/verify/report.hpp"

#include <fmt/format.h>

#include <map>

#include "dualpeg/verify/coverage.hpp"

namespace dualpeg::verify {

namespace {
// At most `width` characters, cut at a space, marked with " …".
std::string clip(const std::string& s, std::size_t width) {
  if (s.size() <= width) return s;
  std::size_t cut = s.rfind(' ', width - 2);
  if (cut == std::string::npos || cut < width / 2) cut = width - 2;
  return s.substr(0, cut) + " …";
}

// What is wrong, words first, with where the error comes from.
std::string verdict_line(const StepResult& r) {
  if (r.what.empty()) return r.note;
  if (r.inheritance == Inheritance::Inherits || r.inheritance == Inheritance::NewError) {
    const std::string from = fmt::format("{}", fmt::join(r.failed_premises, ", "));
    if (!from.empty())
      return r.what + (r.inheritance == Inheritance::Inherits ? " (inherits the error of " + from + ")"
                                                   : " (besides the error of " + from + ")");
  }
  return r.what;
}

std::string correct_line(const StepResult& r) {
  if (r.kind == Kind::Claim || r.derived_text.empty()) return "";
  if (r.kind == Kind::Convention) return r.derived_text == "ccw" ? "ccw (↶+)" : r.derived_text;
  return r.derived_text;
}
}  // namespace

std::string transcription_line(const CheckReport& rep) {
  const LatexSummary lx = rep.latex();
  std::string out = fmt::format("transcription: {} steps' LaTeX agree with their transcription, {} "
                                "disagree, {} unreadable as printed",
                                lx.agree, lx.disagree, lx.unreadable);
  if (!lx.unreadable_steps.empty()) {
    std::vector<std::string> ids;
    for (const auto* r : lx.unreadable_steps) ids.push_back(r->id);
    out += fmt::format(" ({})", fmt::join(ids, ", "));
  }
  out += "\n";
  for (const auto* r : lx.disagreeing)
    out += fmt::format("        DISAGREE {:<10} {}\n", r->id, clip(r->latex_note, 120));
  return out;
}

std::string coverage_line(const CheckReport& rep) {
  if (!rep.coverage) return "";
  const Coverage& c = *rep.coverage;
  std::string out = fmt::format("coverage: {} of {} display equations checked by a step, {} not "
                                "checkable (notation), {} uncovered; {} steps' LaTeX not in the "
                                "paper\n",
                                c.covered, c.equations, c.not_checkable, c.uncovered.size(),
                                c.not_in_paper.size());
  for (const auto& u : c.uncovered)
    out += fmt::format("        UNCOVERED line {:<4} {}{}\n", u.eq.line, u.partly ? "(partly) " : "",
                       clip(u.eq.latex, 100));
  if (!c.not_in_paper.empty())
    out += fmt::format("        not in the paper: {}\n", fmt::join(c.not_in_paper, ", "));
  return out;
}

std::string summary_text(const CheckReport& rep) {
  std::string out = transcription_line(rep) + coverage_line(rep);
  int total = 0, hold = 0;
  for (const auto& s : rep.summary()) {
    total += s.steps;
    hold += s.hold;
    out += fmt::format("§{:<4} {:>3} steps, {:>3} hold, {:>2} fail\n", s.section, s.steps, s.hold,
                       s.fail);
    for (const StepResult* r : s.failing) {
      out += fmt::format("        FAIL {:<14} {}\n", r->id, clip(verdict_line(*r), 120));
      const std::string c = correct_line(*r);
      if (!c.empty()) out += fmt::format("{:<28}correct: {}\n", "", clip(c, 111));
    }
  }
  int num_bad = 0;
  for (const auto& n : rep.numeric)
    if (!n.agrees) ++num_bad;
  out += fmt::format("total: {} steps, {} hold, {} fail", total, hold, total - hold);
  if (!rep.numeric.empty())
    out += fmt::format("; numeric cross-check: {} closed forms on {} geometries, {} disagree with "
                       "the model",
                       rep.numeric.size(), rep.numeric.front().samples, num_bad);
  return out + "\n";
}

nlohmann::json to_json(const CheckReport& rep) {
  nlohmann::json steps = nlohmann::json::array(), numeric = nlohmann::json::array();
  for (const auto& r : rep.steps) {
    nlohmann::json j = {{"id", r.id},
                        {"section", r.section},
                        {"holds", r.holds},
                        {"kind", kind_name(r.kind)},
                        {"printed", r.printed_latex},
                        {"read_as", r.printed_text},
                        {"derived", r.derived_text},
                        {"derived_latex", r.derived_latex},
                        {"note", r.note},
                        {"what", r.what},
                        {"where", r.where},
                        {"unparsed", r.unparsed},
                        {"inheritance", inheritance_name(r.inheritance)},
                        {"failed_premises", r.failed_premises}};
    j["latex_agrees"] = r.latex_agrees ? nlohmann::json(*r.latex_agrees) : nlohmann::json(nullptr);
    j["latex_note"] = r.latex_note;
    j["latex_read_as"] = r.latex_read;
    if (r.follows) j["follows_from_printed_premises"] = *r.follows;
    if (r.corrected_holds) j["holds_with_corrected_premises"] = *r.corrected_holds;
    steps.push_back(j);
  }
  for (const auto& n : rep.numeric)
    numeric.push_back({{"id", n.id},
                       {"section", n.section},
                       {"quantity", n.quantity},
                       {"samples", n.samples},
                       {"printed_max_abs", n.printed_max_abs},
                       {"printed_max_rel", n.printed_max_rel},
                       {"derived_max_abs", n.derived_max_abs},
                       {"derived_max_rel", n.derived_max_rel},
                       {"transcription_max_abs", n.transcription_max_abs},
                       {"disagreeing_samples", n.disagreeing_samples},
                       {"agrees", n.agrees}});
  nlohmann::json sections = nlohmann::json::object();
  const LatexSummary lx = rep.latex();
  int total = 0, hold = 0;
  for (const auto& s : rep.summary()) {
    std::vector<std::string> failing;
    for (const auto* r : s.failing) failing.push_back(r->id);
    sections[s.section] = {{"steps", s.steps}, {"hold", s.hold}, {"fail", s.fail},
                           {"failing", failing}};
    total += s.steps;
    hold += s.hold;
  }
  nlohmann::json out = {{"steps", steps},
          {"numeric", numeric},
          {"summary", {{"steps", total}, {"hold", hold}, {"fail", total - hold},
                       {"sections", sections},
                       {"latex", {{"agree", lx.agree},
                                  {"disagree", lx.disagree},
                                  {"unreadable", lx.unreadable},
                                  {"no_latex", lx.no_latex}}}}}};
  if (!rep.title.empty()) out["paper"] = {{"title", rep.title}, {"authors", rep.authors}};
  if (rep.coverage) {
    const Coverage& c = *rep.coverage;
    nlohmann::json uncovered = nlohmann::json::array(), explained = nlohmann::json::array();
    for (const auto& u : c.uncovered)
      uncovered.push_back({{"line", u.eq.line}, {"latex", u.eq.latex}, {"partly", u.partly}});
    for (const auto& e : c.all)
      if (!e.reason.empty())
        explained.push_back({{"line", e.eq.line}, {"latex", e.eq.latex}, {"reason", e.reason}});
    out["coverage"] = {{"equations", c.equations},
                       {"covered", c.covered},
                       {"uncovered", uncovered},
                       {"not_in_paper", c.not_in_paper},
                       {"not_checkable", explained}};
    out["summary"]["coverage"] = {{"equations", c.equations},
                                  {"covered", c.covered},
                                  {"not_checkable", c.not_checkable},
                                  {"uncovered", c.uncovered.size()},
                                  {"not_in_paper", c.not_in_paper.size()}};
  }
  return out;
}

namespace {
std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\vert ";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}
std::string math(const std::string& s) {
  if (s.empty()) return "";
  std::string out = "$";
  out += cell(s);
  out += '$';
  return out;
}
}  // namespace

std::string report_markdown(const CheckReport& rep, const std::vector<SectionFile>& files,
                            const std::vector<Figure>& figures) {
  std::map<std::string, std::string> titles;
  for (const auto& f : files) titles[f.section] = f.title;
  std::string md = fmt::format(
      "# Verification of *{}*{}\n\n"
      "Generated by `dualpeg verify`: every step of the derivation, as printed, judged against "
      "the contact sets of its manifest (GiNaC); each step's LaTeX read as printed and compared "
      "with its transcription.\n\n## The paper's errors\n\n"
      "| id | section | as printed | correct form | note |\n|---|---|---|---|---|\n",
      rep.title.empty() ? "a derivation" : rep.title,
      rep.authors.empty() ? "" : fmt::format(" ({})", fmt::join(rep.authors, ", ")));
  for (const auto& r : rep.steps)
    if (!r.holds)
      md += fmt::format("| `{}` | {} | {} | {} | {} |\n", r.id, r.section,
                        r.kind == Kind::Claim ? cell(r.printed_latex) : math(r.printed_latex),
                        r.kind == Kind::Claim ? cell(r.derived_text) : math(r.derived_latex),
                        cell(verdict_line(r)));
  md += "\n```\n" + summary_text(rep) + "```\n";
  for (const auto& s : rep.summary()) {
    md += fmt::format("\n## §{} {}\n\n{} steps, {} hold, {} fail.\n\n", s.section,
                      titles[s.section], s.steps, s.hold, s.fail);
    md += "| id | as printed | verdict | correct form | note |\n|---|---|---|---|---|\n";
    for (const auto& r : rep.steps) {
      if (r.section != s.section) continue;
      const bool claim = r.kind == Kind::Claim;
      md += fmt::format("| `{}` | {} | {} | {} | {} |\n", r.id,
                        claim ? cell(r.printed_latex) : math(r.printed_latex),
                        r.holds ? "holds" : "**fails**",
                        r.holds ? "" : (claim ? cell(r.derived_text) : math(r.derived_latex)),
                        cell(r.note));
    }
  }
  const LatexSummary lx = rep.latex();
  md += fmt::format("\n## The print against its transcription\n\n{} steps' LaTeX, read as "
                    "printed, agree with their transcription; {} disagree; {} cannot be read as "
                    "printed (their readings are judged); {} claims are in words.\n\n",
                    lx.agree, lx.disagree, lx.unreadable, lx.no_latex);
  if (!lx.disagreeing.empty() || !lx.unreadable_steps.empty()) {
    md += "| id | LaTeX | note |\n|---|---|---|\n";
    for (const auto* v : {&lx.disagreeing, &lx.unreadable_steps})
      for (const auto* r : *v)
        md += fmt::format("| `{}` | {} | {} |\n", r->id, math(r->printed_latex), cell(r->latex_note));
  }
  if (rep.coverage) {
    const Coverage& c = *rep.coverage;
    md += fmt::format("\n## Coverage of the paper\n\n{} display equations: {} checked by a "
                      "step, {} not checkable statements (below, with the reason), {} "
                      "uncovered.\n\n",
                      c.equations, c.covered, c.not_checkable, c.uncovered.size());
    md += "| line | equation | checked by |\n|---|---|---|\n";
    for (const auto& e : c.all) {
      std::string by;
      for (const auto& id : e.steps) by += (by.empty() ? "" : ", ") + fmt::format("`{}`", id);
      if (!e.reason.empty()) by = "not checkable: " + cell(e.reason);
      else if (e.steps.empty() || e.partly) by = (e.partly ? "**partly**: " : "**uncovered**") + by;
      md += fmt::format("| {} | {} | {} |\n", e.eq.line, math(e.eq.latex), by);
    }
    if (!c.not_in_paper.empty())
      md += fmt::format("\nSteps whose LaTeX is not in the paper verbatim: {}.\n",
                        fmt::join(c.not_in_paper, ", "));
  }
  if (!rep.numeric.empty()) {
    md += fmt::format("\n## Numeric cross-check\n\n{} random valid geometries and force ratios "
                      "per closed form, against lib's numeric model.\n\n",
                      rep.numeric.front().samples);
    md += "| id | quantity | print: max abs | print: max rel | checker: max abs | vs paper.hpp | "
          "agrees |\n|---|---|---|---|---|---|---|\n";
    for (const auto& n : rep.numeric)
      md += fmt::format("| `{}` | {} | {:.3g} | {:.3g} | {:.3g} | {:.3g} | {} |\n", n.id,
                        n.quantity, n.printed_max_abs, n.printed_max_rel, n.derived_max_abs,
                        n.transcription_max_abs, n.agrees ? "yes" : "**no**");
  }
  if (!figures.empty()) {
    md += "\n## Figures\n\n";
    for (const auto& f : figures) md += fmt::format("![{}]({})\n\n*{}*\n\n", f.caption, f.file, f.caption);
  }
  return md;
}

}  // namespace dualpeg::verify
