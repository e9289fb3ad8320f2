// Judge of a gap definition: the exact signed gap of a site, written in x0,
// l, theta, R1, R2, r1, r2, Sh, Sp, against lib's site_state (parts.hpp) at
// random poses.
#include <fmt/format.h>

#include <random>

#include "dualpeg/parts.hpp"

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

void judge_gap(const Step& st, const Step::Definition& d, StepResult& res, State& state) {
  const Equation& eq = st.printed[0];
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
