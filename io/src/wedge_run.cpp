#include "dualpeg/io/wedge_run.hpp"

#include <fmt/format.h>
#include <ginac/ginac.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/states_run.hpp"
#include "dualpeg/io/wedging_report.hpp"
#include "dualpeg/verify/contact_set.hpp"

namespace dualpeg::io {
namespace {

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

}  // namespace

WedgeRun wedge_run(const std::string& contacts, const Geometry& geometry) {
  WedgeRun run;
  const verify::ContactSet set = verify::read_contact_set(contacts);
  run.name = set.name;
  run.g = geometry;
  const auto& s = verify::symbols();
  const Geometry& g = run.g;
  const GiNaC::exmap values = {{s.mu, g.friction.mu},       {s.l, g.l},
                               {s.r1, g.r1},       {s.r2, g.r2},
                               {s.r, g.r()},       {s.d, 2 * g.r()},
                               {s.Sp, g.sp},       {s.Sh, g.sh},
                               {s.lambda, g.lambda()}};
  for (const auto& c : set.contacts) {
    const double nx = evaluate(c.n, values, contacts, c.name, "n");
    if (nx != 1 && nx != -1)
      throw InputError(fmt::format("{}: contact '{}': n = {} at this geometry; a normal along x "
                                   "is 1 or -1",
                                   contacts, c.name, nx));
    run.contacts.push_back({c.name,
                            {evaluate(c.x, values, contacts, c.name, "x"),
                             evaluate(c.z, values, contacts, c.name, "z")},
                            {nx, 0.0},
                            g.friction.mu});
    run.has_ties = run.has_ties || c.tied_to >= 0;
  }
  run.result = wedging_test(run.contacts);
  return run;
}


namespace {

nlohmann::json contacts_json(const std::vector<FrictionContact>& contacts) {
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : contacts)
    cs.push_back({{"site", c.name},
                  {"x", number(c.p.x())},
                  {"z", number(c.p.y())},
                  {"n", {number(c.n.x()), number(c.n.y())}},
                  {"mu", number(c.mu)}});
  return cs;
}

}  // namespace

nlohmann::json wedge_json(const WedgeRun& run) {
  nlohmann::json j = wedging_json(run.result);
  j["name"] = run.name;
  j["geometry"] = geometry_json(run.g);
  j["contacts"] = contacts_json(run.contacts);
  j["ties_ignored"] = run.has_ties;
  return j;
}

nlohmann::json row_wedge_json(const PartsFile& parts, const RowDepthStates& at) {
  nlohmann::json tilts = nlohmann::json::array();
  for (const RowTiltState& t : at.tilts) {
    nlohmann::json j = wedging_json(t.wedging.result);
    j["tilt"] = std::string(1, tilt_sign(t.largest.tilt));
    j["theta"] = t.largest.theta;
    j["offset"] = t.largest.x0;
    j["name"] = t.name;
    // Every touching site, also the one of a single contact (the test needs none).
    j["contacts"] = contacts_json(site_contacts(parts.row, parts.friction,
                                                {t.largest.x0, at.depth, t.largest.theta}, t.largest.active));
    tilts.push_back(std::move(j));
  }
  return {{"parts", row_parts_json(parts)}, {"depth", at.depth}, {"tilts", tilts}};
}

}  // namespace dualpeg::io
