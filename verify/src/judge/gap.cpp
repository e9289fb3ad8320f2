// Judge of a gap definition: the exact signed gap of a site, written in x0,
// l, theta, R1, R2, r1, r2, Sh, Sp, against lib's site_state (parts.hpp) at
// random poses; or, for a site of a row (row.hpp: peg{i}.{left|right}.{tip|mouth}),
// written in x0, l, theta and p_i, r_i, h_i, R_i (peg i's axis and radius, its
// hole's axis and radius) of the N pegs whose p1 … pN the manifest declares,
// against the row's site_state on random rows.
#include <fmt/format.h>

#include <random>

#include "dualpeg/parts.hpp"
#include "dualpeg/row.hpp"

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

// The gap of a row's site against row.hpp's, on 24 random rows of n pegs and poses.
void judge_row_gap(const Equation& eq, const Step::Definition& d, RowSite site, int n,
                   StepResult& res) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  double worst = 0;
  bool numeric_value = true;
  for (int k = 0; k < 24 && numeric_value; ++k) {
    Row row;
    double x = 0;
    for (int i = 0; i < n; ++i) {
      const double r = 0.5 + 4 * U(rng);
      if (i > 0) x += row.pegs.back().r + r + 1 + 10 * U(rng);
      row.pegs.push_back({x, r});
      row.holes.push_back({x + 0.1 * (U(rng) - 0.5), r + 0.01 + 0.5 * U(rng), {}});
    }
    const Pose pose{0.4 * (U(rng) - 0.5), 0.5 + 10 * U(rng), 0.6 * (U(rng) - 0.5)};
    exmap at;
    const auto bind = [&](const std::string& name, double v) {
      if (const auto it = symbol_table().find(name); it != symbol_table().end()) at[it->second] = v;
    };
    bind("x0", pose.x0), bind("l", pose.l), bind("theta", pose.theta);
    for (int i = 0; i < n; ++i) {
      const auto& p = row.pegs[static_cast<std::size_t>(i)];
      const auto& h = row.holes[static_cast<std::size_t>(i)];
      bind(fmt::format("p{}", i + 1), p.x), bind(fmt::format("r{}", i + 1), p.r);
      bind(fmt::format("h{}", i + 1), h.x), bind(fmt::format("R{}", i + 1), h.R);
    }
    const ex v = evalf(eq.last().subs(at));
    if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real()) {
      numeric_value = false;
      break;
    }
    const double extent = row.holes.back().x + row.holes.back().R;
    const double lib = site_state(row, pose, site).gap;
    worst = std::max(worst, std::abs(ex_to<numeric>(v).to_double() - lib) / (1 + extent));
  }
  res.holds = numeric_value && worst <= 1e-12;
  if (!numeric_value)
    res.note = fmt::format("the gap of {} must be written in x0, l, theta and p1…p{n}, r1…r{n}, "
                           "h1…h{n}, R1…R{n} only",
                           d.site, fmt::arg("n", n));
  else
    res.note = fmt::format("against lib's exact gap of {} in a row of {} pegs (row.hpp) at 24 "
                           "random rows and poses: largest difference {:.1e}·(1 + extent){}",
                           d.site, n, worst, res.holds ? "" : ": NOT this site's gap");
}

}  // namespace

void judge_gap(const Step& st, const Step::Definition& d, StepResult& res, State& state) {
  const Equation& eq = st.printed[0];
  if (d.site.starts_with("peg")) {
    // The row's pegs: p1, p2, … as far as the manifest declares them.
    int n = 0;
    while (n < kMaxPegs && symbol_table().count(fmt::format("p{}", n + 1))) ++n;
    RowSite site;
    try {
      site = parse_row_site(d.site, std::max(n, 1));
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: step '{}': {} (the manifest declares the axes p1 to p{})",
                                   st.where, st.id, e.what(), n));
    }
    judge_row_gap(eq, d, site, n, res);
    res.follows = res.holds;
    set_derived(res, {eq});
    if (!res.holds) state.corrected = {};
    return;
  }
  const Site site = parse_site(d.site);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  const auto sym = [](const char* name) -> ex {
    const auto it = symbol_table().find(name);
    return it == symbol_table().end() ? ex(0) : it->second;
  };
  double worst = 0;
  bool numeric_value = true;
  for (int i = 0; i < 24 && numeric_value; ++i) {
    Geometry g;
    g.friction.mu = 0.2;
    g.r1 = 0.5 + 4 * U(rng);
    g.r2 = 0.5 + 4 * U(rng);
    g.sp = g.r1 + g.r2 + 1 + 10 * U(rng);
    g.sh = g.sp + 0.2 * (U(rng) - 0.5);
    const Holes h{g.r1 + 0.01 + 0.5 * U(rng), g.r2 + 0.01 + 0.5 * U(rng)};
    const Pose pose{0.4 * (U(rng) - 0.5), 0.5 + 10 * U(rng), 0.6 * (U(rng) - 0.5)};
    exmap at;
    const std::pair<const char*, double> values[] = {
        {"x0", pose.x0}, {"l", pose.l},  {"theta", pose.theta}, {"R1", h.R1}, {"R2", h.R2},
        {"r1", g.r1},    {"r2", g.r2},   {"Sh", g.sh},          {"Sp", g.sp}};
    for (const auto& [name, v] : values)
      if (const ex x = sym(name); !x.is_zero()) at[x] = v;
    const ex v = evalf(eq.last().subs(at));
    if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real()) {
      numeric_value = false;
      break;
    }
    const double lib = site_state(g, h, pose, site).gap;
    worst = std::max(worst, std::abs(ex_to<numeric>(v).to_double() - lib) / (1 + g.sp));
  }
  res.holds = numeric_value && worst <= 1e-12;
  res.follows = res.holds;
  set_derived(res, {eq});
  if (!numeric_value)
    res.note = fmt::format("the gap of {} must be written in x0, l, theta, R1, R2, r1, r2, Sh, "
                           "Sp only",
                           d.site);
  else
    res.note = fmt::format("against lib's exact gap of {} (parts.hpp) at 24 random poses: "
                           "largest difference {:.1e}·(1 + Sp){}",
                           d.site, worst, res.holds ? "" : ": NOT this site's gap");
  if (!res.holds) state.corrected = {};
}

}  // namespace dualpeg::verify
