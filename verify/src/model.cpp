#include "dualpeg/verify/model.hpp"

#include <fmt/format.h>

#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

// lib's coefficients are ±1/2 and ±1: exact rationals.
ex exact(double v) { return numeric(static_cast<long>(std::lround(2 * v)), 2); }

ex position(const PositionForm& f, Pegs pegs) {
  const auto& s = symbols();
  const ex r1 = pegs == Pegs::Equal ? ex(s.r) : ex(s.r1);
  const ex r2 = pegs == Pegs::Equal ? ex(s.r) : ex(s.r2);
  return exact(f.sp) * s.Sp + exact(f.r1) * r1 + exact(f.r2) * r2 + exact(f.l) * s.l;
}

}  // namespace

std::vector<SymbolicContact> symbolic_contacts(Mode m, Tilt t, Pegs pegs) {
  const auto& s = symbols();
  std::vector<SymbolicContact> out;
  int i = 0;
  for (const auto& c : mode_contacts(m, t)) {
    SymbolicContact sc;
    sc.name = std::string(c.name);
    sc.x = position(x_form(c), pegs);
    sc.z = position(z_form(c), pegs);
    sc.n = exact(normal_x(c));
    sc.tied_to = c.tied_to;
    sc.ratio = c.ratio == Ratio::K ? ex(s.k) : c.ratio == Ratio::Q ? ex(s.q) : ex(1);
    sc.force = s.f.at(static_cast<std::size_t>(i++));
    out.push_back(sc);
  }
  return out;
}

ModelRows model_rows(const std::vector<SymbolicContact>& cs, int moment_sign) {
  const auto& s = symbols();
  ModelRows rows{s.Fx, s.Fz, s.M};
  for (const auto& c : cs) {
    rows.x += c.n * c.force;
    rows.z += -s.mu * c.force;
    rows.moment += moment_sign * (c.z * c.n + s.mu * c.x) * c.force;
  }
  return rows;
}

ex SymbolicLine::moment(const ex& normaliser) const {
  const auto& s = symbols();
  return normaliser * (m * s.Fx + c * s.Fz);
}

SymbolicLine sliding_line(const std::vector<SymbolicContact>& cs, const ex& normaliser) {
  const auto& s = symbols();
  if (cs.empty()) throw InputError("contact set is empty");
  // Tied forces in terms of their base: f_j = ratio·f_base.
  exmap ties;
  lst bases;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto& c = cs[i];
    if (c.tied_to < 0) {
      bases.append(c.force);
      continue;
    }
    if (c.tied_to >= static_cast<int>(cs.size()) || cs[c.tied_to].tied_to >= 0)
      throw InputError(fmt::format("contact {} is tied to a contact that is not an untied one",
                                   c.name));
    ties[c.force] = c.ratio * cs[c.tied_to].force;
  }
  const ModelRows rows = model_rows(cs, +1);
  const ex x = rows.x.subs(ties), z = rows.z.subs(ties), mrow = rows.moment.subs(ties);
  SymbolicLine line;
  if (bases.nops() == 1) {
    // One force group: Fx and Fz fix X (eq. 3); no constraint ties M.
    const ex f = lsolve(z == 0, bases.op(0));
    line.vertical = true;
    line.x = normal(lsolve(x == 0, s.Fx).subs(bases.op(0) == f) / s.Fz);
    return line;
  }
  if (bases.nops() > 2)
    throw InputError(fmt::format(
        "contact set has {} independent normal forces: its equilibria fill a region, not a line",
        bases.nops()));
  ex sol;
  try {
    sol = lsolve(lst{x == 0, z == 0}, bases);
  } catch (const std::exception& e) {
    throw InputError(std::string("contact set: cannot solve the x and z rows: ") + e.what());
  }
  if (sol.nops() != 2)
    throw InputError("contact set: the x and z rows do not fix the two normal forces (parallel "
                     "columns); no sliding line");
  const ex M = lsolve(mrow.subs(sol) == 0, s.M);
  const ex Y = normal(M.subs(s.Fx == s.X * s.Fz) / (normaliser * s.Fz));
  if (Y.has(s.Fz) || !normal(diff(Y, s.X, 2)).is_zero())
    throw InputError("contact set: its sliding line is not linear in X (does a position or "
                     "ratio depend on the load?): Y = " + to_text(Y));
  line.m = normal(diff(Y, s.X));
  line.c = normal(Y.subs(s.X == 0));
  if (line.m.has(s.M) || line.c.has(s.M))
    throw InputError("contact set puts no constraint on the moment: it gives no sliding line");
  return line;
}

std::vector<SymbolicContact> mirror_x(std::vector<SymbolicContact> cs) {
  for (auto& c : cs) {
    c.x = -c.x;
    c.n = -c.n;
  }
  return cs;
}

exmap section_rules(Pegs pegs) {
  const auto& s = symbols();
  exmap m;
  m[s.lambda] = s.l / (2 * s.r * s.mu);
  m[s.d] = 2 * s.r;
  if (pegs == Pegs::Equal) {
    m[s.r1] = s.r;
    m[s.r2] = s.r;
  } else {
    m[s.r] = (s.r1 + s.r2) / 2;
  }
  return m;
}

ex in_model_terms(const ex& e, Pegs pegs) {
  const exmap rules = section_rules(pegs);
  ex cur = e;
  for (int i = 0; i < 4; ++i) {
    const ex next = cur.subs(rules);
    if (next.is_equal(cur)) break;
    cur = next;
  }
  return normal(cur);
}

}  // namespace dualpeg::verify
