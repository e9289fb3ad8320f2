// dualpeg verify (internal) — saying what is wrong with a failing print.
//
// A wrong print is usually one slip: a sign, a term too many, one symbol for
// another (μ r f2 for μ r_c f2), a missing factor (q) or a factor 2. Every
// single edit of the printed expression (and each with the sign of the whole
// flipped as well) is tried against `residual`, an expression that is zero
// exactly when the candidate is right; a quick exact evaluation at two rational
// points sorts the candidates out, the symbolic test confirms the survivor. The
// verdicts never depend on it (checker.cpp judges; this only finds words).
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dualpeg/verify/derivation.hpp"

namespace dualpeg::verify {

class SlipSearch {
 public:
  // arms_of(section): the section's correct moment arms, nullptr when it has none.
  using ArmsOf = std::function<const GiNaC::exmap*(const std::string& section)>;
  explicit SlipSearch(ArmsOf arms_of) : arms_of_(std::move(arms_of)) {}

  // The slip of `printed` (part of step st of file f) in words, "" when no
  // single edit makes `residual` vanish within the budget; *fixed gets the
  // mended print. premise: the terms of the step's premises as printed (a swap
  // to one of them is preferred).
  std::string explain(const SectionFile& f, const Step& st, const GiNaC::ex& printed,
                      const std::function<GiNaC::ex(const GiNaC::ex&)>& residual,
                      const std::set<std::string>& premise, GiNaC::ex* fixed = nullptr);

 private:
  ArmsOf arms_of_;
  // Candidate edits explain() may still try in this run (all steps together):
  // the paper's derivations need about 2200; a fuzzed file full of long wrong
  // prints stops here and falls back to "printed - correct = …".
  long budget_ = 4000;
  std::map<std::string, GiNaC::exmap> point_maps_;  // value_at's maps, by section and point
  std::optional<std::array<GiNaC::exmap, 2>> points_;  // value_at's two rational points

  std::optional<GiNaC::numeric> value_at(const GiNaC::ex& e, const SectionFile& f, int which);
  bool zero(const GiNaC::ex& e, const SectionFile& f) const;
};

}  // namespace dualpeg::verify
