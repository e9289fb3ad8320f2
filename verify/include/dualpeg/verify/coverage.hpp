// dualpeg verify — which display equations of the paper the steps check.
//
// The paper's text (Markdown-like, display math between `$$…$$`) is read for
// its display equations. Each is matched against the steps' `latex` after
// normalisation (whitespace, `&`, `\\`, `\quad`, `\begin{aligned}`, invisible
// `\left.`/`\right.` and a trailing equation tag `\quad (N)` removed): the
// equations are joined in print order and every step's LaTeX is looked for in
// that text, so a step may be one line of an aligned block, a part of a line
// ("A = …, B = …") or span lines the paper breaks. An equation is covered when
// every character of it (bar `,`, `;` and `\text{…}`) lies in a step's match;
// one that is not a checkable statement is listed, with the reason, in the
// manifest's [[not_checked]] (paper.hpp) and counted apart.
//
// Typical use:
//   auto eqs = display_equations(read_text("paper.txt"));
//   Coverage c = coverage(eqs, files, paper.not_checked);
#pragma once

#include <string>
#include <vector>

#include "dualpeg/verify/derivation.hpp"

namespace dualpeg::verify {

struct DisplayEquation {
  int line = 0;        // 1-based line of the paper where `$$` opens
  std::string latex;   // between the `$$`, as printed
};

// A display equation that is not a checkable statement (a notation, a
// definition of the axes), with why — from the manifest.
struct NotChecked {
  std::string latex, reason, where;
};

struct CoveredEquation {
  DisplayEquation eq;
  std::vector<std::string> steps;  // ids of the steps matched in it
  std::string reason;              // not checkable: the manifest's reason
  bool partly = false;             // uncovered, but some of it is matched
};

struct Coverage {
  int equations = 0, covered = 0, not_checkable = 0;
  std::vector<CoveredEquation> all;         // every equation, in print order
  std::vector<CoveredEquation> uncovered;   // neither checked nor explained
  std::vector<std::string> not_in_paper;    // steps whose latex is not in the paper
  std::vector<std::string> unmatched_not_checked;  // [[not_checked]] entries not found
};

// Every `$$…$$` of the text (a `$$` block may span lines). Throws InputError
// for an unclosed `$$`.
std::vector<DisplayEquation> display_equations(const std::string& paper_text,
                                               const std::string& path);
// Every inline `$…$` of the text (the prose's formulas).
std::vector<DisplayEquation> inline_math(const std::string& paper_text);
// `inline_formulas`: where else a step's LaTeX may stand verbatim (a step that
// is only there is in the paper, but covers no display equation).
Coverage coverage(const std::vector<DisplayEquation>& equations,
                  const std::vector<SectionFile>& files,
                  const std::vector<NotChecked>& not_checked = {},
                  const std::vector<DisplayEquation>& inline_formulas = {});

}  // namespace dualpeg::verify
