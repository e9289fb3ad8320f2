// libFuzzer: the derivation-file reader (verify/derivation.hpp) must accept a
// file or throw InputError naming FILE:LINE — never crash, hang or throw
// anything else. What loads is also linked and judged by the checker, which
// likewise may only refuse a step with InputError.
// Seeds: derivations/ itself (scripts/fuzz.sh passes the folder; no copy is
// kept in fuzz/corpus/), plus fuzz/regressions/derivation/.
#include <cstdint>
#include <filesystem>
#include <string>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/paper.hpp"
#include "dualpeg/verify/report.hpp"

// GiNaC's parser leaks the partly built expression when evaluation throws
// (e.g. "Sp/(0*r)": power::eval(): division by zero) — a leak inside
// libginac/libcln, not in dualpeg (every GiNaC object dualpeg holds is a
// reference-counted ex). Suppressed for those two libraries only.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libginac.so\nleak:libcln.so\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // The section's contact sets come from the bundled manifest (read once).
    static const dualpeg::verify::Paper paper = dualpeg::verify::read_manifest(
        (std::filesystem::path(__FILE__).parent_path().parent_path() / "derivations/paper.toml")
            .string());
    auto file = dualpeg::verify::parse_section_toml(text, "fuzz.toml");
    const auto files = dualpeg::verify::link_with_paper({std::move(file)}, paper);
    const dualpeg::verify::CheckReport rep = dualpeg::verify::check(files);
    (void)dualpeg::verify::summary_text(rep);
    (void)dualpeg::verify::to_json(rep).dump();
  } catch (const dualpeg::InputError&) {
  }
  return 0;
}
