// dualpeg verify — a paper as data: the manifest of a derivation folder.
//
// A derivation folder holds `paper.toml` (this manifest) and one TOML file per
// section of steps (derivation.hpp). The manifest is everything the checker
// knows about the paper besides its steps:
//
//   title   = "Jamming Diagram of Dual Pegs"
//   authors = ["…"]
//
//   [[symbol]]                      # every name the steps use beyond the
//   name = "Sp"                     # model's own (Fx Fz M X Y mu l r lambda f1…)
//   latex = 'S_p'                   # how the paper prints it (the LaTeX reader)
//   meaning = "peg centre distance"
//   domain = "positive"             # optional: the symbol is > 0
//   at_least = "r1 + r2"            # optional: a lower bound (Sp >= r1 + r2)
//
//   [[section]]                     # a section whose steps rest on a contact set
//   id = "2.2"                      # the `section` of its step file
//   model = "two-point-inner"       # optional: lib's mode, for the numeric cross-check
//   mirror = [["r1", "r2"]]         # optional: names exchanged by the other tilt
//   [[section.contact]]             # the contact set, in the `derive` format
//   name = "f1"                     # (contact_set.hpp): forces f1, f2 … in order
//   x = "-Sp/2 + r"
//   z = "0"
//   n = -1
//
//   [[not_checked]]                 # a display equation that states nothing to
//   latex = 'y = mx + c …'          # check (notation), with why: coverage.hpp
//   reason = "names the axes of the diagram"
//
// The other tilt of a section is its contact set mirrored x → −x, with the
// `mirror` names exchanged (for pegs of radii r1, r2 the mirrored contacts sit
// on the other peg). A folder without paper.toml is refused.
//
// Typical use:
//   Derivation d = load_derivation_folder("derivations/");
//   CheckReport rep = check(d.files);
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dualpeg/verify/coverage.hpp"
#include "dualpeg/verify/derivation.hpp"

namespace dualpeg::verify {

struct SymbolInfo {
  std::string name, latex, meaning;
};

// A section's contact set as the manifest gives it.
struct SectionContacts {
  std::string where;                        // FILE:LINE of its [[section]]
  std::vector<SymbolicContact> contacts;    // tilt "+"
  std::vector<SymbolicContact> mirrored;    // tilt "−": x → −x, `mirror` names exchanged
  std::optional<Mode> mode;                 // lib's mode, when named (numeric cross-check)
};

struct Paper {
  std::string path, title;
  std::vector<std::string> authors;
  std::vector<SymbolInfo> symbols;
  std::vector<NotChecked> not_checked;
  std::map<std::string, SectionContacts> sections;  // by section id
  Domain domain;                                    // from the symbols' domain and at_least
};

// Reads a manifest (declaring its symbols). Throws InputError naming FILE:LINE.
Paper read_manifest(const std::string& path);
// Gives each file the contact set of its section, then links them
// (derivation.hpp's link_derivations). load_derivation_folder also refuses a
// manifest section without a step file.
std::vector<SectionFile> link_with_paper(std::vector<SectionFile> files, const Paper& paper);

struct Derivation {
  Paper paper;
  std::vector<SectionFile> files;  // sorted, linked, each with its contact set
};

// Reads dir/paper.toml (declaring its symbols), then every other *.toml of dir
// as a section file, and gives each section its contact set. Throws InputError
// naming FILE:LINE.
Derivation load_derivation_folder(const std::string& dir);

}  // namespace dualpeg::verify
