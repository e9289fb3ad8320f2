// dualpeg verify — a contact set as data: the `derive` TOML format, also used
// by a derivation folder's manifest for each section (verify/paper.hpp).
//
// A contact set is a list of point contacts in the frame of docs/design.md (x
// right, z down, mouths at z = −l): each has a name, a position p_OC = (x, z)
// given as expressions, a normal direction along x (n = 1 or −1, or an
// expression), and optionally a tie f_this = ratio · f_base to another contact.
//
//   name = "single peg (Whitney)"
//   symbols = ["h"]                    # optional: extra names the expressions use
//   [[contact]]
//   name = "tip"                       # any name, unique in the set
//   x = "r"
//   z = "0"
//   n = -1
//   tied_to = "mouth"                  # optional
//   ratio = "k"                        # with tied_to: a ratio ≥ 0 of normal forces
//
// Positions and ratios are geometry: they may not use the wrench (Fx, Fz, M),
// the diagram's axes (X, Y) or a normal force. A ratio must be positive for
// every positive value of its parameters (k, not −k or 1 − k).
//
// Typical use:
//   ContactSet set = read_contact_set("examples/contacts/single-peg.toml");
//   SymbolicLine L = sliding_line(set.contacts, symbols().r);
#pragma once

#include <string>
#include <vector>

#include "dualpeg/verify/model.hpp"

namespace dualpeg::verify {

// The most contacts one set may list (a file's [[contact]] tables).
inline constexpr std::size_t kMaxContacts = 16;

struct ContactSet {
  std::string name;                       // the file's `name` ("contact set" if none)
  std::vector<SymbolicContact> contacts;  // forces f1, f2, … in file order
};

// Reads a contacts file. Throws InputError "FILE:LINE: what" for every
// malformed or meaningless entry (see above); nothing is silently dropped.
ContactSet read_contact_set(const std::string& path);
ContactSet parse_contact_set_toml(const std::string& text, const std::string& path);

}  // namespace dualpeg::verify
