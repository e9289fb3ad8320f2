// dualpeg wedge — can a contact set wedge: does a non-zero set of contact
// forces, each inside its friction cone, balance itself with no applied wrench
// (wedging.hpp)? The contact set is a file in the format of `dualpeg derive`
// (verify/contact_set.hpp: one reader for both); its symbolic positions are
// evaluated with the geometry options (--geometry, --mu --l --d | --r1 --r2
// --sp --sh, default: the bundled geometry, μ at every contact). Normals are
// the file's n = ±1 along x (the small-angle contacts). Ties (tied_to, ratio)
// belong to the sliding line: here every contact's force is free in its cone,
// and the output says so.
//
// With --parts FILE --depth L instead (any number of pegs, row.hpp): per tilt
// sign the state the parts reach at that depth, its exact contacts (any
// number) and the exact test of them (wedging.hpp's LP).
#include <fmt/format.h>

#include <iostream>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/io/wedge_run.hpp"
#include "dualpeg/parse.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

struct WedgeOptions {
  std::string contacts, json, parts;
  std::optional<double> depth;
  GeometryOptions geometry;
};

std::string summary(const WedgeRun& run) {
  const Geometry& g = run.g;
  std::string s = fmt::format("{}: wedging {}\n", echo(run.name, run.name.size()),
                              run.result.possible ? "possible" : "not possible");
  s += fmt::format("  {}\n", echo(run.result.reason, run.result.reason.size()));  // names the contacts
  s += fmt::format("  geometry: mu={} l={} r1={} r2={} sp={} sh={}\n", g.friction.mu, g.l, g.r1, g.r2, g.sp,
                   g.sh);
  if (run.result.possible) {
    s += "  witness (normal forces sum to 1; tangential along t = (n_z, -n_x)):\n";
    for (std::size_t i = 0; i < run.contacts.size(); ++i) {
      const auto& c = run.contacts[i];
      const auto& f = run.result.witness[i];
      s += fmt::format("    {:<6} at ({:.6g}, {:.6g})  n = {}x  normal {:.6g}  tangential {:+.6g}\n",
                       echo(c.name, c.name.size()), c.p.x(), c.p.y(), c.n.x() > 0 ? '+' : '-', f.normal, f.tangential);
    }
  }
  if (run.has_ties) s += fmt::format("  note: {}\n", kTiesNote);
  return s;
}

std::string row_summary(const PartsFile& parts, const RowDepthStates& at) {
  std::string s = parts_summary(parts) + fmt::format("depth {}:\n", at.depth);
  for (const RowTiltState& t : at.tilts) {
    const WedgingResult& w = t.wedging.result;
    s += fmt::format("  tilt {}: theta = {:.6g} rad at x0 = {:.6g}: {}: wedging {}\n", tilt_sign(t.largest.tilt),
                     t.largest.theta, t.largest.x0, t.name, w.possible ? "possible" : "not possible");
    if (!w.reason.empty()) s += fmt::format("    {}\n", w.reason);
    const auto contacts = site_contacts(parts.row, parts.friction, {t.largest.x0, at.depth, t.largest.theta},
                                        t.largest.active);
    const bool witness = w.witness.size() == contacts.size();
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const FrictionContact& c = contacts[i];
      s += fmt::format("      {:<16} at ({:.6g}, {:.6g})  n = ({:.6g}, {:.6g})", c.name, c.p.x(), c.p.y(), c.n.x(),
                       c.n.y());
      if (witness) s += fmt::format("  normal {:.6g}  tangential {:+.6g}", w.witness[i].normal, w.witness[i].tangential);
      s += "\n";
    }
  }
  return s;
}

void run_row(const WedgeOptions& o) {
  if (!o.depth) throw InputError("wedge --parts needs --depth L");
  if (!(*o.depth > 0)) throw InputError(fmt::format("--depth must be > 0 (got {})", *o.depth));
  const PartsFile parts = resolve_row(o.parts, o.geometry);
  const RowDepthStates at = states_at_depth(parts.row, parts.friction, *o.depth);
  if (!o.json.empty()) write_output(o.json, row_wedge_json(parts, at).dump(2) + "\n");
  if (!is_standard_output(o.json)) std::cout << row_summary(parts, at);
}

void add_wedge(CLI::App& app) {
  auto o = std::make_shared<WedgeOptions>();
  auto* cmd = app.add_subcommand(
      "wedge", "can a contact set wedge (self-balanced forces inside the friction cones)?");
  cmd->add_option("--contacts", o->contacts, "contact set (TOML, the format of `derive`)")
      ->type_name("FILE.toml");
  add_geometry_options(*cmd, o->geometry);
  add_parts_options(*cmd, o->parts, o->depth);
  cmd->add_option("--json", o->json, "write the result as JSON (- for stdout)")->type_name("FILE|-");
  cmd->callback([o] {
    OutputPlan plan;  // the destination first: exit 2 before any work, never over an input
    plan.add_input("--contacts", o->contacts);
    plan.add_input("--geometry", o->geometry.file);
    plan.add_input("--parts", o->parts);
    plan.add("--json", o->json);
    plan.check();
    if (o->contacts.empty() == o->parts.empty())
      throw InputError("give either --contacts FILE or --parts FILE --depth L");
    if (!o->parts.empty()) return run_row(*o);
    if (o->depth) throw InputError("--depth goes with --parts (a contact set's positions use l)");
    // A contact set has no paper mode: the bundled geometry without a spacing
    // condition (one-point's) is the default.
    const WedgeRun run = wedge_run(o->contacts, resolve_geometry(o->geometry, Mode::OnePoint));
    if (!o->json.empty()) write_output(o->json, wedge_json(run).dump(2) + "\n");
    if (!is_standard_output(o->json)) std::cout << summary(run);
  });
}
DUALPEG_COMMAND(add_wedge);

}  // namespace
}  // namespace dualpeg::cli
