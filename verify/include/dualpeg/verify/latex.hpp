// dualpeg verify — a reader for the LaTeX the paper prints.
//
// The paper's display math is read as printed into GiNaC equations, so that
// each step's transcription (`printed`, GiNaC syntax) can be compared with the
// print itself. What the reader understands, and nothing else:
//   numbers, Latin letters (one letter is one name: `rF_z` is r·F_z, `kr_2` is
//   k·r_2), subscripts (`S_p`, `r_{a}`, `f_1`), Greek letters (`\mu`, `\lambda`
//   …); + − = / · (`\cdot`, `\times`) and implicit multiplication; `^` with an
//   integer; `\frac{a}{b}`; brackets ( ) [ ] { } with or without `\left` and
//   `\right` (`\left.`/`\right.` are invisible); `\begin{aligned}`, `&`, `\\`
//   (a line that ends or starts with an operator continues the previous one);
//   separators `\quad`, `\text{…}`, `,` and `;` between equations; equation
//   tags `(N)` and references `(1)/(2)`; row headings `\sum F_x` with the
//   direction arrows `+ \rightarrow`, `\downarrow +`, `\curvearrowleft +`,
//   `\curvearrowright +` (a heading side of a chain is dropped: `\sum F_x =
//   F_x + f_1 = 0` reads as F_x + f_1 = 0).
// Names resolve through the LaTeX names of the symbol table (expr.hpp's
// symbol_table(): S_p is Sp, r_a is r_a, \mu is mu); an unknown name is an
// error. Whatever is not readable as printed is an InputError with the reason:
// two printed lines with no operator between them, a bracket closed that was
// never opened, a name nobody declared. Depth and length are limited as in
// every reader (expr.hpp).
//
// Typical use:
//   LatexReading r = read_latex("F_z = \\mu f_1 + \\mu f_2", "2.2.toml:31");
//   // r.equations[0]: Fz = mu*f1 + mu*f2
#pragma once

#include <string>
#include <vector>

#include "dualpeg/verify/expr.hpp"

namespace dualpeg::verify {

struct LatexReading {
  std::vector<Equation> equations;  // the chains a = b = c, in print order
  int moment_arrow = 0;             // +1 \curvearrowleft (↶+), −1 \curvearrowright (↷+), 0 none
  std::vector<std::string> tags;    // equation numbers "(7)" printed with it, as "7"
};

// Reads `latex`. Throws InputError "where: LaTeX not readable as printed: why".
LatexReading read_latex(const std::string& latex, const std::string& where);

// Whether `latex` read as `reading` says the same as `printed`: the same
// number of equations, each chain of the same length, every side equal as an
// expression (no abbreviation expanded: a transcription is literal).
bool same_equations(const std::vector<Equation>& latex, const std::vector<Equation>& printed);

}  // namespace dualpeg::verify
