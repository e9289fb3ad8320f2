// libFuzzer: the streamed wrench CSV path of `classify --csv` — bytes read
// from a file descriptor by LineReader (a small line cap and buffer, so the
// refill and over-long-line paths run), rows by WrenchCsvReader, each row
// checked (wrench_problem) and classified. Any outcome but rows or an
// InputError is a finding. The number grammar is checked against strtod as an
// independent oracle: what read_number accepts, strtod reads the same.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <sys/mman.h>
#include <unistd.h>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/wrench_csv.hpp"
#include "dualpeg/parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dualpeg::Geometry g = dualpeg::default_geometry(dualpeg::Mode::ThreePointOuter);
  static const dualpeg::Region region = dualpeg::jamming_region(dualpeg::Mode::ThreePointOuter, g);
  const std::string text(reinterpret_cast<const char*>(data), size);

  const dualpeg::Number n = dualpeg::read_number(text);
  if (n.status == dualpeg::NumberStatus::Ok && text.find("inf") == std::string::npos &&
      n.value != std::strtod(text.c_str(), nullptr))
    __builtin_trap();

  const int fd = ::memfd_create("fuzz.csv", 0);
  if (fd < 0) return 0;
  if (::write(fd, data, size) != static_cast<ssize_t>(size) || ::lseek(fd, 0, SEEK_SET) != 0) {
    ::close(fd);
    return 0;
  }
  try {
    dualpeg::io::WrenchCsvReader reader("fuzz.csv");
    dualpeg::io::LineReader lines(fd, "fuzz.csv", {}, 64);
    std::string_view line;
    while (lines.next(line))
      if (auto row = reader.line(line))
        if (row->error.empty() && dualpeg::io::wrench_problem(row->wrench, g.r()).empty())
          (void)dualpeg::classify(region, g.r(), row->wrench);
  } catch (const dualpeg::InputError&) {
  }
  ::close(fd);
  return 0;
}
