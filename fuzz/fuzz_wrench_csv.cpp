// libFuzzer: the wrench CSV reader and the classifier behind it must turn any
// input into rows or an InputError — never crash or throw anything else.
#include <cstdint>
#include <string_view>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/wrench_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dualpeg::Geometry g = dualpeg::default_geometry(dualpeg::Mode::TwoPointInner);
  static const dualpeg::Region region = dualpeg::jamming_region(dualpeg::Mode::TwoPointInner, g);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    for (const auto& row : dualpeg::io::parse_wrench_csv(text, "fuzz.csv"))
      if (row.error.empty()) (void)dualpeg::classify(region, g.r(), row.wrench);
  } catch (const dualpeg::InputError&) {
  }
  return 0;
}
