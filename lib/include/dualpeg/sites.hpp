// dualpeg — the vocabulary of contact sites: which peg, which side, which level.
//
// A contact sits at one of eight sites on the parts, named
// `{left|right}.{inner|outer}.{tip|mouth}` (issue 10): on the left or the right
// peg, on the peg's outer side (away from the other peg) or inner side (towards
// it), at the tip corner (z = 0) or on the peg's side at the hole mouth
// (z = −l). These words are independent of the numbers; contacts.hpp places a
// site in the frame O of geometry.hpp, modes.hpp lists the sites of each of the
// paper's contact modes.
//
// Typical use:
//   dualpeg::Contact c{"f1", Peg::Left, Side::Outer, Level::Mouth};
//   std::string s = dualpeg::site_name(c);        // "left.outer.mouth"
#pragma once

#include <string>
#include <string_view>

namespace dualpeg {

// Tilt "+" is the tilt drawn in the paper's figures 2–11 (tips shifted to +x
// against the pegs' upper parts); tilt "−" is its mirror image.
enum class Tilt { Plus, Minus };
inline char tilt_sign(Tilt t) { return t == Tilt::Plus ? '+' : '-'; }

enum class Peg { Left, Right };      // centre at x = −Sp/2 (radius r1) / +Sp/2 (r2)
enum class Side { Outer, Inner };    // side facing away from / towards the other peg
enum class Level { Tip, Mouth };     // z = 0 (tip corner) / z = −l (hole mouth)
enum class Ratio { None, K, Q };     // the paper's force ratios: f = k·f_base, f = q·f_base

// One contact of a mode, as a site on the parts (independent of the numbers).
struct Contact {
  std::string_view name;       // the paper's name, "f1" … "f4"
  Peg peg;
  Side side;
  Level level;
  Ratio ratio = Ratio::None;   // when not None: f_this = ratio · f_[tied_to]
  int tied_to = -1;            // index of the base contact in the mode's list
};

// The site's name in the spelling, e.g. "left.outer.mouth".
std::string site_name(const Contact& c);

}  // namespace dualpeg
