// dualpeg verify — the contact model of lib/ in symbols.
//
// The same definition as the numeric model (equilibrium.hpp): contact i at
// p_OC = (x_i, z_i) with normal n_i (±x) and friction μ·f_i upward adds the
// column (n_i, −μ, z_i·n_i + μ·x_i) to the rows ΣFx, ΣFz, ΣM (↶+, M = z·Fx −
// x·Fz). Positions come from lib's x_form/z_form, so the checker judges the
// paper against the very contact sites the numeric model uses.
//
// Typical use:
//   auto cs = symbolic_contacts(Mode::TwoPointInner, Tilt::Plus, Pegs::Equal);
//   ModelRows rows = model_rows(cs, +1);          // the equilibrium rows = 0
//   SymbolicLine line = sliding_line(cs, symbols().r);   // Y = m X + c
#pragma once

#include <string>
#include <vector>

#include "dualpeg/contacts.hpp"
#include "dualpeg/verify/expr.hpp"

namespace dualpeg::verify {

// Equal pegs (§2.2–2.5): r1 = r2 = r. Unequal (§2.6): r1, r2 free, r = (r1+r2)/2.
enum class Pegs { Equal, Unequal };

struct SymbolicContact {
  std::string name;       // "f1" …
  GiNaC::ex x, z;         // position p_OC
  GiNaC::ex n;            // normal direction n_x (±1, or an expression for user sets)
  int tied_to = -1;       // index of the base contact, −1 when untied
  GiNaC::ex ratio = 1;    // f_this = ratio · f_base when tied
  GiNaC::symbol force;    // the unknown f_i
};

// The contacts of a mode from lib's mode_contacts (names f1… as the paper's).
std::vector<SymbolicContact> symbolic_contacts(Mode m, Tilt t, Pegs pegs);

// The three equilibrium rows, each an expression equal to zero, in the untied
// forces. `moment_sign` = +1 writes ΣM in ↶+ (the project's convention), −1 in
// ↷+: then M is the applied moment measured clockwise and every contact moment
// changes sign.
struct ModelRows {
  GiNaC::ex x, z, moment;
};
ModelRows model_rows(const std::vector<SymbolicContact>& cs, int moment_sign);

// The sliding line of a contact set: Y = m·X + c with X = Fx/Fz and
// Y = M/(normaliser·Fz) (↶+), or the vertical X = x for one force group.
// Throws InputError when the set has more than two independent forces or its
// x and z rows cannot be solved for them.
struct SymbolicLine {
  bool vertical = false;
  GiNaC::ex x;      // when vertical
  GiNaC::ex m, c;   // otherwise
  GiNaC::ex at(const GiNaC::ex& X) const { return m * X + c; }
  // The applied moment on the line, M(Fx, Fz) = normaliser·(m·Fx + c·Fz).
  GiNaC::ex moment(const GiNaC::ex& normaliser) const;
};
SymbolicLine sliding_line(const std::vector<SymbolicContact>& cs, const GiNaC::ex& normaliser);

// The contact set mirrored x → −x (the other tilt of a user's contact set).
std::vector<SymbolicContact> mirror_x(std::vector<SymbolicContact> cs);

// The substitutions that put an expression of a section in the model's
// variables: λ = l/(2rμ), d = 2r, and r = (r1+r2)/2 (unequal) or r1 = r2 = r.
GiNaC::exmap section_rules(Pegs pegs);
// e with the rules applied (repeatedly) and normalised.
GiNaC::ex in_model_terms(const GiNaC::ex& e, Pegs pegs);

}  // namespace dualpeg::verify
