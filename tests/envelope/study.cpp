// The envelope study (envelope.hpp: envelope_study), what the command line and
// Python both run: the Ipopt → NLopt fallback gives NLopt's own envelope (as
// compute_envelope computes it directly) with a note, every sweep is compared
// with the references, and the option words are refused naming the field.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"

using namespace dualpeg;

TEST_CASE("envelope_study falls back from Ipopt to NLopt and says so") {
  // docs/robustness.md "Solver fallback": Ipopt does not converge on this box.
  const double inf = INFINITY;
  const EnvelopeProblem p(Mode::FourPoint, default_geometry(Mode::FourPoint),
                          {.k = {0, inf}, .q = Range{0, inf}, .mu = Range{0.01, 10}});
  EnvelopeStudyOptions o;
  o.samples = 21;
  o.solvers = EnvelopeSolvers::Ipopt;
  std::vector<std::string> noted;
  o.on_note = [&](std::string_view n) { noted.emplace_back(n); };
  const EnvelopeStudy st = envelope_study(p, o);
  REQUIRE(st.runs.size() == 1);
  CHECK(st.runs[0].solver == Solver::NLopt);
  REQUIRE(st.notes.size() == 1);
  CHECK(st.notes == noted);
  CHECK(st.notes[0].rfind("Ipopt failed (", 0) == 0);
  const Envelope direct = compute_envelope(p, 21, {.solver = Solver::NLopt});
  CHECK(max_deviation(st.envelope(), direct) == 0);
  CHECK(st.runs[0].deviation == max_deviation(direct, reference_envelope(p, 21, Reference::Structure)));
  // Without the references there is nothing to deviate from.
  o.references = false;
  const EnvelopeStudy bare = envelope_study(p, o);
  CHECK(std::isnan(bare.runs[0].deviation));
  CHECK(bare.structure.samples.empty());
  CHECK(max_deviation(bare.envelope(), direct) == 0);
}

TEST_CASE("envelope_study with both solvers answers with NLopt's envelope, the fan at mu_lo") {
  const EnvelopeProblem p(Mode::ThreePointOuter, default_geometry(Mode::ThreePointOuter),
                          {.k = {0.5, 3}, .q = std::nullopt, .mu = Range{0.1, 0.3}});
  EnvelopeStudyOptions o;
  o.samples = 31;
  o.solvers = EnvelopeSolvers::Both;
  o.fan_k = {0.5, 3};
  std::vector<std::string> stages;
  o.on_stage = [&](std::string_view s) { stages.emplace_back(s); };
  const EnvelopeStudy st = envelope_study(p, o);
  REQUIRE(st.runs.size() == 2);
  CHECK(st.runs[0].solver == Solver::Ipopt);
  CHECK(st.runs[1].solver == Solver::NLopt);
  CHECK(&st.envelope() == &st.runs[1].envelope);
  CHECK(st.notes.empty());
  CHECK(stages == std::vector<std::string>{"structure reference", "grid reference", "ipopt sweep",
                                           "nlopt sweep", "guaranteed region and worst case"});
  CHECK(st.fan_geometry.friction.mu == 0.1);
  REQUIRE(st.fan.lines.size() == 2);
  CHECK(st.fan.lines[1].kq.k == 3);
  // Two free coordinates (t_k, mu): the grid's budget min(20000, 2e7/31) = 20000
  // points per X, 141 per coordinate (141^2 = 19881 <= 20000 < 142^2).
  CHECK(st.grid_points == 141);
}

TEST_CASE("the envelope's option words are refused naming the field") {
  CHECK(parse_envelope_solvers("both", "--solver") == EnvelopeSolvers::Both);
  CHECK(parse_nlopt_global("mlsl", "nlopt_global") == NloptGlobal::MlslLds);
  CHECK_THROWS_WITH(parse_envelope_solvers("simplex", "solver"),
                    "solver must be ipopt, nlopt or both (got 'simplex')");
  CHECK_THROWS_WITH(parse_nlopt_global("Direct-L", "--nlopt-global"),
                    "--nlopt-global must be direct-l or mlsl (got 'Direct-L')");
  CHECK_THROWS_AS(parse_envelope_solvers("", "solver"), InputError);
}
