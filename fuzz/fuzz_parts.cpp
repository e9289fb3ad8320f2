// libFuzzer: the parts file reader (io/parts_file.hpp, issue 23) must accept a
// valid file or throw InputError — never crash, hang or throw anything else;
// and parts it accepts must give their states, forming depth and wedging at
// every depth and tilt tried (row.hpp) without anything but InputError.
#include <cstdint>
#include <string_view>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/row.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const dualpeg::io::PartsFile p = dualpeg::io::parse_parts_toml(text, "fuzz.toml");
    const double extent = p.row.holes.back().x + p.row.holes.back().R - (p.row.holes.front().x - p.row.holes.front().R);
    for (double depth : {1e-3 * extent, 0.1 * extent, extent}) (void)dualpeg::states_at_depth(p.row, p.friction, depth);
    for (double tilt : {-1e-2, 1e-4, 0.3}) (void)dualpeg::forming_state(p.row, p.friction, tilt);
  } catch (const dualpeg::InputError&) {
  }
  return 0;
}
