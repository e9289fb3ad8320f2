// dualpeg wedge — can a contact set wedge: does a non-zero set of contact
// forces, each inside its friction cone, balance itself with no applied wrench
// (wedging.hpp)? The contact set is a file in the format of `dualpeg derive`
// (verify/contact_set.hpp: one reader for both); its symbolic positions are
// evaluated with the geometry options (--geometry, --mu --l --d | --r1 --r2
// --sp --sh, default: the bundled geometry, μ at every contact). Normals are
// the file's n = ±1 along x (the small-angle contacts). Ties (tied_to, ratio)
// belong to the sliding line: here every contact's force is free in its cone,
// and the output says so.
#include <fmt/format.h>
#include <ginac/ginac.h>

#include <iostream>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/contact_set.hpp"
#include "support/command.hpp"
#include "support/json.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/wedging_report.hpp"

namespace dualpeg::cli {
namespace {

struct WedgeOptions {
  std::string contacts, json;
  GeometryOptions geometry;
};

struct WedgeRun {
  std::string name;
  Geometry g;
  std::vector<FrictionContact> contacts;
  bool has_ties = false;
  WedgingResult result;
};

// The value of a position expression at the geometry; refuses expressions
// that keep a symbol without a value (k, q, X, …), naming the contact and field.
double evaluate(const GiNaC::ex& e, const GiNaC::exmap& values, const std::string& path,
                const std::string& contact, const char* field) {
  GiNaC::ex v;
  try {
    v = GiNaC::evalf(e.subs(values, GiNaC::subs_options::no_pattern));
  } catch (const std::exception& err) {  // e.g. a pole: 1/(l - 5) at l = 5
    throw InputError(fmt::format("{}: contact '{}': {} = '{}' cannot be evaluated at this "
                                 "geometry ({})",
                                 path, contact, field, verify::to_text(e), err.what()));
  }
  if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
    throw InputError(fmt::format(
        "{}: contact '{}': {} = '{}' has no number at this geometry (positions may use mu, l, r, "
        "r1, r2, d, Sp, Sh, lambda)",
        path, contact, field, verify::to_text(e)));
  const double x = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  if (!std::isfinite(x))
    throw InputError(fmt::format("{}: contact '{}': {} is not finite at this geometry", path,
                                 contact, field));
  return x;
}

WedgeRun compute(const WedgeOptions& o) {
  WedgeRun run;
  const verify::ContactSet set = verify::read_contact_set(o.contacts);
  run.name = set.name;
  // A contact set has no paper mode: the bundled geometry without a spacing
  // condition (one-point's) is the default.
  run.g = resolve_geometry(o.geometry, Mode::OnePoint);
  const auto& s = verify::symbols();
  const Geometry& g = run.g;
  const GiNaC::exmap values = {{s.mu, g.mu},       {s.l, g.l},
                               {s.r1, g.r1},       {s.r2, g.r2},
                               {s.r, g.r()},       {s.d, 2 * g.r()},
                               {s.Sp, g.sp},       {s.Sh, g.sh},
                               {s.lambda, g.lambda()}};
  for (const auto& c : set.contacts) {
    const double nx = evaluate(c.n, values, o.contacts, c.name, "n");
    if (nx != 1 && nx != -1)
      throw InputError(fmt::format("{}: contact '{}': n = {} at this geometry; a normal along x "
                                   "is 1 or -1",
                                   o.contacts, c.name, nx));
    run.contacts.push_back({c.name,
                            {evaluate(c.x, values, o.contacts, c.name, "x"),
                             evaluate(c.z, values, o.contacts, c.name, "z")},
                            {nx, 0.0},
                            g.mu});
    run.has_ties = run.has_ties || c.tied_to >= 0;
  }
  run.result = wedging_test(run.contacts);
  return run;
}

constexpr const char* kTiesNote =
    "ties (tied_to, ratio) are not used: each contact's force is free in its friction cone";

nlohmann::json to_json(const WedgeRun& run) {
  nlohmann::json j = wedging_json(run.result);
  j["name"] = run.name;
  j["geometry"] = geometry_json(run.g);
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : run.contacts)
    cs.push_back({{"site", c.name},
                  {"x", number(c.p.x())},
                  {"z", number(c.p.y())},
                  {"n", {number(c.n.x()), number(c.n.y())}},
                  {"mu", number(c.mu)}});
  j["contacts"] = cs;
  j["ties_ignored"] = run.has_ties;
  return j;
}

std::string summary(const WedgeRun& run) {
  const Geometry& g = run.g;
  std::string s = fmt::format("{}: wedging {}\n", run.name,
                              run.result.possible ? "possible" : "not possible");
  s += fmt::format("  {}\n", run.result.reason);
  s += fmt::format("  geometry: mu={} l={} r1={} r2={} sp={} sh={}\n", g.mu, g.l, g.r1, g.r2, g.sp,
                   g.sh);
  if (run.result.possible) {
    s += "  witness (normal forces sum to 1; tangential along t = (n_z, -n_x)):\n";
    for (std::size_t i = 0; i < run.contacts.size(); ++i) {
      const auto& c = run.contacts[i];
      const auto& f = run.result.witness[i];
      s += fmt::format("    {:<6} at ({:.6g}, {:.6g})  n = {}x  normal {:.6g}  tangential {:+.6g}\n",
                       c.name, c.p.x(), c.p.y(), c.n.x() > 0 ? '+' : '-', f.normal, f.tangential);
    }
  }
  if (run.has_ties) s += fmt::format("  note: {}\n", kTiesNote);
  return s;
}

void add_wedge(CLI::App& app) {
  auto o = std::make_shared<WedgeOptions>();
  auto* cmd = app.add_subcommand(
      "wedge", "can a contact set wedge (self-balanced forces inside the friction cones)?");
  cmd->add_option("--contacts", o->contacts, "contact set (TOML, the format of `derive`)")
      ->required()
      ->type_name("FILE.toml");
  add_geometry_options(*cmd, o->geometry);
  cmd->add_option("--json", o->json, "write the result as JSON (- for stdout)")->type_name("FILE|-");
  cmd->callback([o] {
    const WedgeRun run = compute(*o);
    if (!o->json.empty()) write_output(o->json, to_json(run).dump(2) + "\n");
    if (o->json != "-") std::cout << summary(run);
  });
}
DUALPEG_COMMAND(add_wedge);

}  // namespace
}  // namespace dualpeg::cli
