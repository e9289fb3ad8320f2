// Judge of a convention: the stated ↶+/↷+ against the physical sites. Read in
// that convention, the section's moment row must put every contact where the
// model has it (mouth contacts at z = −l, above the tips: section.cpp).
#include <fmt/format.h>

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

void judge(const Context& cx, const SectionFile& f, const Step& st,
           const Step::Convention& conv, StepResult& res, State&) {
  const Section& sec = cx.section_of(f);
  res.printed_text = convention_name(conv.moment_sign);
  if (!sec.moment_row || sec.moment_row->as<Step::Row>().convention != st.id) {
    res.holds = false;
    res.note = "no moment row of the section uses this convention";
    return;
  }
  res.holds = sec.physical_sign == conv.moment_sign;
  res.derived_text = sec.physical_sign > 0 ? "ccw" : sec.physical_sign < 0 ? "cw" : "none";
  res.derived_latex = sec.physical_sign > 0   ? "\\curvearrowleft +"
                      : sec.physical_sign < 0 ? "\\curvearrowright +"
                                              : "";
  if (res.holds) {
    res.note = fmt::format("read {}, the moment row puts every contact at its site: {}",
                           conv_symbol(conv.moment_sign), sec.implied_note);
  } else {
    if (sec.physical_sign)
      res.what = fmt::format("printed {} where {} is meant: read {}, {} puts a mouth contact "
                             "below the tips",
                             conv_symbol(conv.moment_sign), conv_symbol(sec.physical_sign),
                             conv_symbol(conv.moment_sign), sec.moment_row->id);
    res.note = fmt::format(
        "read {}, the moment row {} puts {} — a mouth contact below the tips (z = +l), no "
        "physical site; it is a {} row",
        conv_symbol(conv.moment_sign), sec.moment_row->id, sec.implied_note,
        sec.physical_sign ? conv_symbol(sec.physical_sign) : "no-convention");
  }
}

}  // namespace dualpeg::verify
