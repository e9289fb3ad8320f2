// dualpeg CLI — the geometry, mode and force-ratio options shared by the
// subcommands.
//
// Geometry comes from --geometry FILE.toml (the format: dualpeg/io/geometry_file.hpp)
// and/or the flags --mu --l --d | --r1 --r2 --sp --sh (a flag overrides the
// file). With neither, the bundled default geometry of the mode is used
// (geometry.hpp: default_geometry). The mode's Sp/Sh condition is enforced
// unless --any-spacing is given.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dualpeg/equilibrium.hpp"
#include "dualpeg/io/geometry_file.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/parts.hpp"
#include "dualpeg/vocabulary.hpp"

namespace dualpeg::cli {

// The io layer's readers and builders (dualpeg/io/), used unqualified in the commands.
using namespace dualpeg::io;

// A vocabulary's words, in its order, for CLI11's IsMember (vocabulary.hpp: the one table).
template <class E, std::size_t N>
std::vector<std::string> words_of(const Vocabulary<E, N>& words) {
  std::vector<std::string> out;
  for (const auto& w : words) out.emplace_back(w.name);
  return out;
}

struct GeometryOptions {
  std::string file;
  std::optional<double> mu, l, d, r1, r2, sp, sh;
  std::optional<double> hole_d, hole_r1, hole_r2;  // --D | --R1 --R2 (parts.hpp: Holes)
  bool any_spacing = false;
};
void add_geometry_options(CLI::App& cmd, GeometryOptions& o);
// The validated geometry for the mode (file, flags, defaults; condition check).
Geometry resolve_geometry(const GeometryOptions& o, Mode m);
// The pegs and, when given (--D | --R1 --R2, or the file's D | R1, R2), the
// holes, validated together (parts.hpp: validate). Without pegs' options or a
// file the pegs are default_geometry(fallback). The mode condition is not
// checked: with holes the state follows from the parts (states.hpp). A command
// that takes the depth from its own option (states --depth, insert) passes it
// as depth: it stands in for l (the file's l is then not needed, --l refused).
struct PartsSpec {
  Geometry g;
  std::optional<Holes> holes;
};
PartsSpec resolve_parts(const GeometryOptions& o, Mode fallback,
                        std::optional<double> depth = std::nullopt);

// --parts FILE: any number of pegs in a row and their holes (the format:
// dualpeg/io/parts_file.hpp), instead of the dual-peg geometry options.
void add_parts_option(CLI::App& cmd, std::string& file);
// --parts FILE and the --depth L its state is taken at (wedge, diagram, classify).
void add_parts_options(CLI::App& cmd, std::string& file, std::optional<double>& depth);
// The parts file, read and validated; throws InputError when a geometry
// option (--geometry, --mu, --r1, --D, …) is given beside it: the file holds
// the parts and μ, and nothing overrides it.
PartsFile resolve_row(const std::string& file, const GeometryOptions& o);
// The parts in the summaries' first line ("parts: mu=0.2, 3 pegs: peg1 x=-12
// r=3 in x=-12 R=3.02 (c=0.02); …"), and a note when a hole has a chamfer
// that the command does not use.
std::string parts_summary(const PartsFile& p);

// --mode MODE (required).
void add_mode_option(CLI::App& cmd, std::string& mode);

// --k, --q: a number >= 0 or "inf" (default 1 each).
struct RatioOptions {
  std::optional<std::string> k, q;
};
void add_ratio_options(CLI::App& cmd, RatioOptions& o);
// The ratios for mode m; throws InputError for a malformed value or for a ratio
// the mode does not have (--k for a one- or two-point mode, --q but for four-point).
ForceRatios resolve_ratios(const RatioOptions& o, Mode m);
// Parses a force-ratio value ("inf" allowed); throws InputError naming `what`.
double parse_ratio(const std::string& text, const std::string& what);
// Parses a finite number by the one grammar (dualpeg/parse.hpp); throws
// InputError naming `what`.
double parse_number(const std::string& text, const std::string& what);
// A whole number in [lo, hi] (0 <= lo), read exactly by the same grammar
// (dualpeg/parse.hpp: parse_whole; so no hex, no blanks, no sign tricks: `1e6`
// is a million); throws InputError naming `what`.
long parse_count(const std::string& text, const std::string& what, long lo, long hi);
// A sample count: parse_count within the one range of sample counts
// (parse.hpp: kMaxSamples = 2^53), or a command's smaller cap hi.
std::uint64_t parse_samples(const std::string& text, const std::string& what,
                            std::uint64_t lo = 1, std::uint64_t hi = kMaxSamples);
// "A,B,C": required to names.size() numbers by the same grammar, each named
// "what NAME" in a message (an empty field, as in "1,,2" or "1,", is refused).
std::vector<double> parse_numbers(const std::string& text, const std::string& what,
                                  const std::vector<std::string>& names, std::size_t required);
// A whole number in [0, 2^64 - 1] (a seed), read exactly by the same grammar
// (every uint64 is reachable, `1e19` included). Throws InputError naming `what`.
std::uint64_t parse_uint64(const std::string& text, const std::string& what);

}  // namespace dualpeg::cli
