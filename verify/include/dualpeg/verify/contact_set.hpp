// dualpeg verify — a user's own contact set, the TOML format of `dualpeg derive`
// (and `dualpeg wedge`), read into the checker's symbolic contacts.
//
//   name = "single peg (Whitney)"
//   [[contact]]
//   name = "f1"        # f1 … f4
//   x = "-r"           # position p_OC in the frame of DESIGN.md (z down)
//   z = "-l"
//   n = 1              # normal direction along x: 1 or -1
//   tied_to = "f1"     # optional: this force = ratio · that force
//   ratio = "k"
// Expressions use the checker's names (mu l r r1 r2 Sp k q …).
//
// Typical use:
//   ContactSet set = read_contact_set("my.toml");   // throws InputError
//   SymbolicLine line = sliding_line(set.contacts, symbols().r);
#pragma once

#include <string>
#include <vector>

#include "dualpeg/verify/model.hpp"

namespace dualpeg::verify {

struct ContactSet {
  std::string name;                       // the file's `name`, "contact set" if absent
  std::vector<SymbolicContact> contacts;  // in file order, forces f1 … f4
};

// Reads a contacts file / parses its TOML text (`path` names it in messages).
// Throws InputError "PATH:LINE: what is wrong" for an unreadable file,
// malformed TOML, unknown keys, a missing or ill-typed field, more than 4
// contacts, n not ±1, a tie to no other contact. (The same names as the
// checker's richer reader on its branch, so that one replaces the other.)
ContactSet read_contact_set(const std::string& path);
ContactSet parse_contact_set_toml(const std::string& text, const std::string& path);

}  // namespace dualpeg::verify
