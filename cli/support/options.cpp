#include "support/options.hpp"

#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <limits>

#include "dualpeg/errors.hpp"
#include "dualpeg/geometry.hpp"
#include "dualpeg/io/states_run.hpp"
#include "dualpeg/io/wrench_csv.hpp"
#include "dualpeg/parse.hpp"

namespace dualpeg::cli {

double parse_number(const std::string& text, const std::string& what) {
  const Number n = read_number(text);
  if (n.status != NumberStatus::Ok)
    throw InputError(fmt::format("{} {} (got '{}')", what, number_problem(n.status), echo(text)));
  if (!std::isfinite(n.value)) throw InputError(fmt::format("{} must be finite (got '{}')", what, echo(text)));
  return n.value;
}

long parse_count(const std::string& text, const std::string& what, long lo, long hi) {
  return static_cast<long>(
      parse_whole(text, what, static_cast<std::uint64_t>(lo), static_cast<std::uint64_t>(hi)));
}

std::uint64_t parse_samples(const std::string& text, const std::string& what, std::uint64_t lo,
                            std::uint64_t hi) {
  return parse_whole(text, what, lo, std::min(hi, kMaxSamples));
}

std::vector<double> parse_numbers(const std::string& text, const std::string& what,
                                  const std::vector<std::string>& names, std::size_t required) {
  // Fields as in a CSV row (wrench_csv.hpp: blanks around a field and quotes allowed).
  const auto fields = split_fields(text);
  const std::vector<std::string> parts = fields ? std::vector<std::string>(fields->begin(), fields->end())
                                                : std::vector<std::string>{};
  if (!fields || parts.size() < required || parts.size() > names.size())
    throw InputError(fmt::format("{} must be {} ({}{} numbers; got '{}')", what, fmt::join(names, ","),
                                 required == names.size() ? "" : fmt::format("{} to ", required),
                                 names.size(), echo(text)));
  std::vector<double> out;
  for (std::size_t i = 0; i < parts.size(); ++i)
    out.push_back(parse_number(parts[i], fmt::format("{} {}", what, names[i])));
  return out;
}

std::uint64_t parse_uint64(const std::string& text, const std::string& what) {
  return parse_whole(text, what, 0, std::numeric_limits<std::uint64_t>::max());
}

double parse_ratio(const std::string& text, const std::string& what) {
  const Number n = read_number(text);
  if (n.status == NumberStatus::Malformed)
    throw InputError(fmt::format("{} must be a number >= 0 or 'inf' (got '{}')", what, echo(text)));
  if (n.status != NumberStatus::Ok)
    throw InputError(fmt::format("{} {} (got '{}'; write 'inf' for an infinite ratio)", what,
                                 number_problem(n.status), echo(text)));
  if (n.value < 0) throw InputError(fmt::format("{} must be >= 0 (got '{}')", what, echo(text)));
  return n.value;
}

void add_geometry_options(CLI::App& cmd, GeometryOptions& o) {
  const auto number = [&cmd](const char* flag, std::optional<double>& target, const char* help) {
    cmd.add_option_function<std::string>(
           flag, [flag, &target](const std::string& s) { target = parse_number(s, flag); }, help)
        ->type_name("NUM")
        ->group("Geometry");
  };
  cmd.add_option("--geometry", o.file, "geometry file (TOML: mu, l, d | r1, r2, sp, sh)")
      ->type_name("FILE")
      ->group("Geometry");
  number("--mu", o.mu, "friction coefficient (> 0)");
  number("--l", o.l, "insertion depth (> 0)");
  number("--d", o.d, "peg diameter, both pegs (> 0)");
  number("--r1", o.r1, "left peg radius (> 0)");
  number("--r2", o.r2, "right peg radius (> 0)");
  number("--sp", o.sp, "peg centre distance (>= r1 + r2)");
  number("--sh", o.sh, "hole centre distance (> 0)");
  number("--D", o.hole_d, "hole diameter, both holes (> peg diameter)");
  number("--R1", o.hole_r1, "left hole radius (> r1)");
  number("--R2", o.hole_r2, "right hole radius (> r2)");
  cmd.add_flag("--any-spacing", o.any_spacing,
               "analyse the mode even when Sp/Sh violate its condition (paper §2)")
      ->group("Geometry");
}

void add_parts_option(CLI::App& cmd, std::string& file) {
  cmd.add_option("--parts", file,
                 "parts file: any number of pegs and their holes (TOML: mu, [[peg]] x r, [[hole]] x R)")
      ->type_name("FILE")
      ->group("Geometry");
}

void add_parts_options(CLI::App& cmd, std::string& file, std::optional<double>& depth) {
  add_parts_option(cmd, file);
  cmd.add_option_function<std::string>(
         "--depth", [&depth](const std::string& s) { depth = parse_number(s, "--depth"); },
         "with --parts: the depth of P's origin below the mouths (> 0)")
      ->type_name("L");
}

PartsFile resolve_row(const std::string& file, const GeometryOptions& o) {
  const bool any_geometry = !o.file.empty() || o.mu || o.l || o.d || o.r1 || o.r2 || o.sp || o.sh ||
                            o.hole_d || o.hole_r1 || o.hole_r2 || o.any_spacing;
  if (any_geometry)
    throw InputError(
        "--parts holds the pegs, the holes and mu: give it without --geometry, --mu, --d, --r1, --r2, "
        "--sp, --sh, --D, --R1, --R2 or --any-spacing");
  return read_parts_file(file);
}

std::string parts_summary(const PartsFile& p) {
  std::string s = fmt::format("parts: mu={}, {} peg{}", p.friction.mu, p.row.size(), p.row.size() == 1 ? "" : "s");
  for (int i = 0; i < p.row.size(); ++i) {
    const RowPeg& peg = p.row.pegs[static_cast<std::size_t>(i)];
    const RowHole& h = p.row.holes[static_cast<std::size_t>(i)];
    s += fmt::format("{} peg{} x={} r={} in x={} R={} (c={:.6g})", i == 0 ? ":" : ";", i + 1, peg.x, peg.r,
                     h.x, h.R, h.R - peg.r);
  }
  s += "\n";
  if (has_chamfer(p.row)) s += fmt::format("  note: {}\n", kSharpMouthsNote);
  return s;
}

Geometry resolve_geometry(const GeometryOptions& o, Mode m) {
  if (o.hole_d || o.hole_r1 || o.hole_r2)
    throw InputError("holes (--D, --R1, --R2) are not used by this command");
  if (o.d && (o.r1 || o.r2)) throw InputError("give either --d or --r1 and --r2, not both");
  const bool any_flag = o.mu || o.l || o.d || o.r1 || o.r2 || o.sp || o.sh;
  Geometry g;
  if (!o.file.empty()) {
    g = read_geometry_file(o.file);
  } else if (any_flag) {
    const auto need = [](const std::optional<double>& v, const char* flag) {
      if (!v)
        throw InputError(fmt::format(
            "missing {}: give all of --mu --l --d (or --r1 --r2) --sp --sh, or --geometry FILE",
            flag));
      return *v;
    };
    g.friction.mu = need(o.mu, "--mu");
    g.l = need(o.l, "--l");
    g.sp = need(o.sp, "--sp");
    g.sh = need(o.sh, "--sh");
    if (!o.d && !(o.r1 && o.r2)) need(o.d, "--d (or both --r1 and --r2)");
  } else {
    g = default_geometry(m);
  }
  if (o.mu) g.friction.mu = *o.mu;
  if (o.l) g.l = *o.l;
  if (o.sp) g.sp = *o.sp;
  if (o.sh) g.sh = *o.sh;
  if (o.d) g.r1 = g.r2 = *o.d / 2;
  if (o.r1) g.r1 = *o.r1;
  if (o.r2) g.r2 = *o.r2;
  validate(g);
  if (!o.any_spacing) check_mode_condition(g, m);
  return g;
}

PartsSpec resolve_parts(const GeometryOptions& o, Mode fallback, std::optional<double> depth) {
  if (depth && o.l) throw InputError("this command takes the depth from its own option, not --l");
  PartsSpec parts;
  GeometryOptions pegs = o;
  pegs.hole_d = pegs.hole_r1 = pegs.hole_r2 = std::nullopt;
  pegs.any_spacing = true;  // the condition is the mode's, not the parts'
  if (!o.file.empty()) {
    pegs.file.clear();
    const Geometry from_file = read_geometry_file(o.file, &parts.holes, depth);
    // Flags override the file (resolve_geometry's rule), so start from it.
    if (!pegs.mu) pegs.mu = from_file.friction.mu;
    if (!pegs.l) pegs.l = from_file.l;
    if (!pegs.sp) pegs.sp = from_file.sp;
    if (!pegs.sh) pegs.sh = from_file.sh;
    if (!pegs.d) {
      if (!pegs.r1) pegs.r1 = from_file.r1;
      if (!pegs.r2) pegs.r2 = from_file.r2;
    }
  }
  if (depth && (pegs.mu || pegs.d || pegs.r1 || pegs.r2 || pegs.sp || pegs.sh)) pegs.l = depth;
  parts.g = resolve_geometry(pegs, fallback);
  if (depth) parts.g.l = *depth;
  if (o.hole_d && (o.hole_r1 || o.hole_r2))
    throw InputError("give either --D or --R1 and --R2, not both");
  if ((o.hole_r1 || o.hole_r2) && !(o.hole_r1 && o.hole_r2))
    throw InputError("give both --R1 and --R2 (or --D)");
  if (o.hole_d) parts.holes = Holes{*o.hole_d / 2, *o.hole_d / 2};
  if (o.hole_r1) parts.holes = Holes{*o.hole_r1, *o.hole_r2};
  if (parts.holes) validate(parts.g, *parts.holes);
  return parts;
}

void add_mode_option(CLI::App& cmd, std::string& mode) {
  cmd.add_option("--mode", mode, mode_name_list())
      ->required()
      ->type_name("MODE");
}

void add_ratio_options(CLI::App& cmd, RatioOptions& o) {
  cmd.add_option_function<std::string>(
         "--k", [&o](const std::string& s) { o.k = s; },
         "force ratio k >= 0 or inf (three-, four-point; default 1)")
      ->type_name("K");
  cmd.add_option_function<std::string>(
         "--q", [&o](const std::string& s) { o.q = s; }, "force ratio q >= 0 or inf (four-point; default 1)")
      ->type_name("Q");
}

ForceRatios resolve_ratios(const RatioOptions& o, Mode m) {
  // A ratio the mode does not have would be ignored: refuse it.
  if (o.k && !mode_uses_k(m))
    throw InputError(fmt::format("--k: {} contact has no force ratio k (only three- and four-point "
                                 "contact have)",
                                 mode_name(m)));
  if (o.q && !mode_uses_q(m))
    throw InputError(fmt::format("--q: {} contact has no force ratio q (only four-point contact has)",
                                 mode_name(m)));
  return {o.k ? parse_ratio(*o.k, "--k") : 1.0, o.q ? parse_ratio(*o.q, "--q") : 1.0};
}

}  // namespace dualpeg::cli
