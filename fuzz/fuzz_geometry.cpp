// libFuzzer: the geometry TOML reader must accept a valid file or throw
// InputError — never crash, hang or throw anything else.
#include <cstdint>
#include <string_view>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/geometry_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const dualpeg::Geometry g = dualpeg::io::parse_geometry_toml(text, "fuzz.toml");
    // A geometry that passed validation must give a diagram for every mode.
    for (dualpeg::Mode m : dualpeg::kAllModes) (void)dualpeg::jamming_region(m, g);
  } catch (const dualpeg::InputError&) {
  }
  return 0;
}
