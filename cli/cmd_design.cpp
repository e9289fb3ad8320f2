// dualpeg design — the support compliance within bounds that inserts without
// jamming or wedging for every error in a box and every μ in a range, with the
// least peak insertion force (design.hpp, issue 13). Every solver's answer is
// checked on the full error grid and compared with a grid reference over the
// compliance box (no optimiser).
#include <fmt/format.h>
#include <iostream>
#include <optional>
#include <set>
#include <unistd.h>

#include "dualpeg/design.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/design_json.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/vocabulary.hpp"
#include "insertion_options.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

struct DesignCliOptions {
  GeometryOptions geometry;
  std::string chamfer = "0", error_box, mu_range, bounds;
  std::string parts;  // --parts FILE (a row)
  bool chamfer_given = false;
  DesignObjective objective = DesignObjective::PeakFz;
  std::string depth_max, steps = "60", box_points = "5", mu_points = "2", reference_points = "3";
  DesignSolvers solvers = DesignSolvers::NLopt;
  DesignOptions budget;
  std::string json;
};

// "LO:HI" of any sign (the error box): two numbers by the one grammar.
Range parse_interval(const std::string& text, const std::string& what) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw InputError(fmt::format("{} expects LO:HI (got '{}')", what, echo(text)));
  return {parse_number(text.substr(0, colon), what + " LO"), parse_number(text.substr(colon + 1), what + " HI")};
}

// Splits "a,b,c" into exactly `count` items.
std::vector<std::string> split(const std::string& text, const std::string& flag, std::size_t count,
                               const std::string& shape) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count) throw InputError(fmt::format("{} expects {} (got '{}')", flag, shape, echo(text)));
  return out;
}

ErrorBox parse_error_box(const std::string& text) {
  const auto parts = split(text, "--error-box", 2, "EPS:EPS,THETA:THETA");
  return {parse_interval(parts[0], "--error-box EPS"), parse_interval(parts[1], "--error-box THETA")};
}

// The command line's names of the compliance axes in --bounds (main's kFlagSpelling
// spells the fields "bounds.kx" ... the same way).
constexpr Vocabulary<ComplianceAxis, 3> kBoundWords = {
    {{ComplianceAxis::Kx, "KX"}, {ComplianceAxis::Ktheta, "KTHETA"}, {ComplianceAxis::Lc, "LC"}}};
static_assert(in_enum_order(kBoundWords));

// "KX=A:B,KTHETA=A:B,LC=A:B", each name once.
ComplianceBounds parse_bounds(const std::string& text) {
  const std::string shape = "KX=A:B,KTHETA=A:B,LC=A:B";
  ComplianceBounds b;
  std::set<ComplianceAxis> seen;
  for (const std::string& item : split(text, "--bounds", 3, shape)) {
    const auto eq = item.find('=');
    const auto axis = eq == std::string::npos ? std::nullopt : find_word(kBoundWords, item.substr(0, eq));
    if (!axis || !seen.insert(*axis).second)
      throw InputError(fmt::format("--bounds expects {} (got '{}')", shape, echo(text)));
    b[*axis] = parse_range(item.substr(eq + 1), fmt::format("--bounds {}", name_of(kBoundWords, *axis)),
                           range_kind(*axis));
  }
  return b;
}

// The design problem, and the geometry as given (its μ and l are not the
// design's, which uses the μ range and the end depth; the JSON echoes them).
DesignProblem problem_from(const DesignCliOptions& o, Geometry& given) {
  DesignProblem d;
  d.depth_max = parse_number(o.depth_max, "--depth-max");
  if (!o.parts.empty()) {
    if (o.chamfer_given)
      throw InputError("--chamfer goes with the dual-peg options: with --parts each hole's chamfer is the file's");
    const PartsFile parts = resolve_row(o.parts, o.geometry);
    d.row = parts.row;
    given.friction = parts.friction;  // echoed with the parts; the design's μ is --mu-range
  } else {
    const ChamferedParts parts = resolve_chamfered_parts(o.geometry, o.chamfer, "design", d.depth_max);
    given = parts.g;
    d.parts = parts.g;
    d.holes = parts.holes;
    d.chamfer = parts.chamfer;
  }
  d.errors = parse_error_box(o.error_box);
  d.mu = parse_range(o.mu_range, "--mu-range", RangeKind::Friction);
  d.bounds = parse_bounds(o.bounds);
  d.objective = o.objective;
  d.steps = static_cast<int>(parse_count(o.steps, "--steps", 1, 100000));
  d.box_points = static_cast<int>(parse_count(o.box_points, "--box-points", 2, 50));
  d.mu_points = static_cast<int>(parse_count(o.mu_points, "--mu-points", 1, 20));
  validate(d);
  return d;
}

void add_design(CLI::App& app) {
  auto o = std::make_shared<DesignCliOptions>();
  auto* cmd = app.add_subcommand(
      "design", "the support compliance within bounds that inserts for every error and mu, least peak force");
  add_chamfered_parts_options(*cmd, o->geometry, o->chamfer);
  add_parts_option(*cmd, o->parts);
  cmd->add_option("--error-box", o->error_box, "lateral error and tilt (rad) ranges of the support")
      ->type_name("EPS:EPS,THETA:THETA")
      ->required();
  cmd->add_option("--mu-range", o->mu_range, "friction range")->type_name("A:B")->required();
  cmd->add_option("--bounds", o->bounds, "compliance box: stiffnesses > 0, LC >= 0")
      ->type_name("KX=A:B,KTHETA=A:B,LC=A:B")
      ->required();
  cmd->add_option_function<std::string>(
         "--objective", [o](const std::string& s) { o->objective = parse_objective(s); },
         "what to minimise: peak-fz (default)")
      ->type_name("peak-fz");
  cmd->add_option("--depth-max", o->depth_max, "nominal depth of the tips at the last step")
      ->type_name("L")
      ->required();
  cmd->add_option("--steps", o->steps, "depth steps of each insertion run (default 60)")->type_name("N");
  cmd->add_option("--box-points", o->box_points, "error grid of the check, points per axis (default 5)")
      ->type_name("N");
  cmd->add_option("--mu-points", o->mu_points, "mu values from A to B (default 2: the ends)")->type_name("N");
  cmd->add_option_function<std::string>(
         "--solver", [o](const std::string& s) { o->solvers = parse_design_solvers(s, "--solver"); },
         "nlopt, ipopt or both (default nlopt)")
      ->check(CLI::IsMember(words_of(kDesignSolverChoices)));
  cmd->add_option("--reference-points", o->reference_points,
                  "grid reference over the compliance box, points per free axis, 2 to 20 (default 3)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--global-evaluations",
         [o](const std::string& s) { o->budget.global_evaluations = static_cast<int>(parse_count(s, "--global-evaluations", 1, 100000)); },
         "NLopt DIRECT-L budget (default 60)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--local-evaluations",
         [o](const std::string& s) { o->budget.local_evaluations = static_cast<int>(parse_count(s, "--local-evaluations", 1, 100000)); },
         "NLopt COBYLA budget (default 40)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--max-iterations",
         [o](const std::string& s) { o->budget.ipopt_iterations = static_cast<int>(parse_count(s, "--max-iterations", 1, 100000)); },
         "Ipopt iteration limit (default 15)")
      ->type_name("N");
  cmd->add_option("--json", o->json, "write the result as JSON")->type_name("FILE|-");
  cmd->callback([o, cmd] {
    OutputPlan plan;
    plan.add_input("--geometry", o->geometry.file);
    plan.add_input("--parts", o->parts);
    plan.add("--json", o->json);
    plan.check();
    o->chamfer_given = cmd->get_option("--chamfer")->count() > 0;
    Geometry given;
    const DesignProblem d = problem_from(*o, given);
    const int reference_points = static_cast<int>(parse_count(o->reference_points, "--reference-points", 2, 20));
    // Stage-by-stage progress on stderr, only when it is a terminal.
    const bool terminal = ::isatty(STDERR_FILENO) == 1;
    const auto stage = [terminal](const char* what) {
      if (terminal) std::cerr << "\r\033[Kdualpeg design: " << what << " ..." << std::flush;
    };
    const DesignStudy st = design_study(d, o->solvers, o->budget, reference_points, stage);
    if (terminal) std::cerr << "\r\033[K" << std::flush;
    if (!o->json.empty()) write_output(o->json, design_json(given, d, st).dump(2) + "\n");
    if (!is_standard_output(o->json)) std::cout << design_report(st);
  });
}
DUALPEG_COMMAND(add_design);

}  // namespace
}  // namespace dualpeg::cli
