// Judge of the claims decided on samples: "least" (which contact state is
// reached first) and "wedging" (lib's exact wedging test on a contact set).
// A condition (strict inequalities, all > 0) is compared with a truth
// computed another way on random points of the domain: a point where they
// differ is a counterexample; agreement on every point is evidence, not proof.
#include <fmt/format.h>

#include <random>

#include "dualpeg/wedging.hpp"

#include "judge.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

// A verdict decided on samples.
struct Sampled {
  bool holds = false;
  std::string derived, note;
};
constexpr int kClaimSamples = 400;

// The step's special case (given = "c2 = c1") as a substitution.
exmap given_map(const Step::Claim& c) {
  exmap m;
  for (const auto& eq : c.given.equations) m[eq.lhs] = eq.last();
  return m;
}
// A sample point in words: "Sh = 0.9554, Sp = 0.9093, …".
std::string point_text(const std::vector<symbol>& vars, const std::vector<double>& x) {
  std::string out;
  for (std::size_t i = 0; i < vars.size(); ++i)
    out += fmt::format("{}{} = {:.4g}", i ? ", " : "", vars[i].get_name(), x[i]);
  return out;
}
// The condition in words: "a > 0 and b > 0".
std::string condition_text(const Step::Claim& c) {
  std::string out;
  for (const auto& e : c.condition) out += (out.empty() ? "" : " and ") + to_text(e) + " > 0";
  return out;
}

// Draws points of the domain (each symbol uniform in (0, scale)) and
// compares the condition with `truth`; `truth` returns nullopt on a tie.
template <class Truth>
Sampled sample_claim(const Step& st, const Step::Claim& c, std::vector<symbol> vars, double scale,
                     const Truth& truth) {
  const exmap g = given_map(c);
  std::vector<Compiled> cond, dom;
  for (const auto& e : c.condition) cond.emplace_back(expand(e.subs(g)), vars);
  for (const auto& d : c.domain) dom.emplace_back(expand(d.subs(g)), vars);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, scale);
  std::vector<double> x(vars.size());
  int accepted = 0, both = 0, neither = 0;
  for (int draw = 0; draw < 50 * kClaimSamples && accepted < kClaimSamples; ++draw) {
    for (auto& v : x) v = U(rng);
    bool inside = true;
    for (const auto& d : dom) inside = inside && d(x.data()) > 0;
    if (!inside) continue;
    bool says = true, tie = false;
    for (const auto& e : cond) {
      const double v = e(x.data());
      tie = tie || std::abs(v) < 1e-9 * scale;
      says = says && v > 0;
    }
    const std::optional<bool> is = truth(x);
    if (tie || !is) continue;
    ++accepted;
    if (says != *is)
      return {false, "",
              fmt::format("counterexample: at {} the condition says {} but it is {}",
                          point_text(vars, x), says ? "yes" : "no", *is ? "so" : "not so")};
    (says ? both : neither) += 1;
  }
  if (accepted < kClaimSamples / 4)
    throw InputError(fmt::format("{}: step '{}': its domain gave {} usable samples of {} "
                                 "(widen it)",
                                 st.where, st.id, accepted, kClaimSamples));
  return {true, "",
          fmt::format("agrees on {} random points of the domain ({} where it holds, {} where "
                      "not){}",
                      accepted, both, neither,
                      c.given.equations.empty() ? "" : ", given " + c.given.text)};
}

// "least": the first state's room (θ·l at which it is reached) is the least.
Sampled least_room(const Context& cx, const Step& st, const Step::Claim& c, bool corrected) {
  const exmap g = given_map(c);
  std::vector<ex> rooms;
  std::set<ex, ex_is_less> names;
  for (const auto& id : c.states) {
    const State& ps = cx.state(id);
    const auto& eqs = corrected ? ps.corrected : ps.printed;
    rooms.push_back(expand(eqs.at(0).last().subs(g)));
    collect_symbols(rooms.back(), names);
  }
  for (const auto& e : c.condition) collect_symbols(e.subs(g), names);
  for (const auto& d : c.domain) collect_symbols(d.subs(g), names);
  const std::vector<symbol> vars = by_name(names);
  std::vector<Compiled> room;
  for (const auto& r : rooms) room.emplace_back(r, vars);
  Sampled out = sample_claim(st, c, vars, 1.0, [&](const std::vector<double>& x) {
    const double first = room[0](x.data());
    bool least = true;
    for (std::size_t j = 1; j < room.size(); ++j) {
      const double other = room[j](x.data());
      if (std::abs(other - first) < 1e-9) return std::optional<bool>{};
      least = least && first < other;
    }
    return std::optional<bool>{least};
  });
  std::string rooms_text;
  for (std::size_t j = 0; j < rooms.size(); ++j)
    rooms_text += fmt::format("{}{}: {}", j ? ", " : "", c.states[j], to_text(rooms[j]));
  out.derived = fmt::format("{} is reached first (least room theta*l) exactly when {}; rooms "
                            "{}",
                            c.states[0], condition_text(c), rooms_text);
  return out;
}

// "wedging": lib's exact wedging test (wedging.hpp, an LP over the cone
// edges) on the section's contact set, against the condition.
Sampled wedging(const Context& cx, const Step& st, const Step::Claim& c) {
  const Section& sec = cx.section_of(st, c.sections[0]);
  const Pegs pegs = sec.file->pegs;
  const exmap g = given_map(c);
  std::set<ex, ex_is_less> names{symbols().mu};
  struct Placed {
    ex x, z, n;
  };
  std::vector<Placed> placed;
  for (const auto& ct : sec.plus) {
    placed.push_back({in_model_terms(ct.x.subs(g), pegs), in_model_terms(ct.z.subs(g), pegs),
                      in_model_terms(ct.n, pegs)});
    for (const ex& e : {placed.back().x, placed.back().z, placed.back().n})
      collect_symbols(e, names);
  }
  Step::Claim model = c;  // the condition and domain in model terms (d = 2r …)
  for (auto& e : model.condition) e = in_model_terms(e.subs(g), pegs);
  for (auto& d : model.domain) d = in_model_terms(d.subs(g), pegs);
  for (const auto& e : model.condition) collect_symbols(e, names);
  for (const auto& d : model.domain) collect_symbols(d, names);
  const std::vector<symbol> vars = by_name(names);
  std::size_t mu_index = 0;
  for (std::size_t i = 0; i < vars.size(); ++i)
    if (vars[i].is_equal(symbols().mu)) mu_index = i;
  std::vector<std::array<Compiled, 3>> at;
  for (const auto& p : placed)
    at.push_back({Compiled(p.x, vars), Compiled(p.z, vars), Compiled(p.n, vars)});
  Sampled out = sample_claim(st, model, vars, 5.0, [&](const std::vector<double>& x) {
    std::vector<FrictionContact> cs;
    for (std::size_t i = 0; i < at.size(); ++i)
      cs.push_back({sec.plus[i].name,
                    {at[i][0](x.data()), at[i][1](x.data())},
                    Eigen::Vector2d(at[i][2](x.data()), 0).normalized(),
                    x[mu_index]});
    return std::optional<bool>{wedging_test(cs).possible};
  });
  out.derived = fmt::format("the contacts of {} wedge (lib's wedging LP) exactly when {}",
                            c.sections[0], condition_text(model));
  return out;
}

}  // namespace

void judge_sampled_claim(const Context& cx, const Step& st, const Step::Claim& c,
                         StepResult& res) {
  const bool least = c.claim == ClaimKind::Least;
  const Sampled judged = least ? least_room(cx, st, c, false) : wedging(cx, st, c);
  res.holds = judged.holds;
  res.corrected_holds = least ? least_room(cx, st, c, true).holds : judged.holds;
  res.derived_text = judged.derived;
  res.derived_latex = judged.derived;
  res.note = judged.note;
}

}  // namespace dualpeg::verify
