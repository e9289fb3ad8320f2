// dualpeg verify — the paper's derivation, equation by equation: what is
// right, what is wrong and what the correct form is (issue 3). The steps are
// read from derivations/*.toml, judged symbolically against lib's contact model
// (verify/checker.hpp) and the closed forms cross-checked on 10^4 random
// geometries (verify/numeric.hpp). Exit 0 whenever the check ran.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/files.hpp"
#include "dualpeg/paper.hpp"
#include "dualpeg/verify/coverage.hpp"
#include "dualpeg/verify/numeric.hpp"
#include "dualpeg/verify/paper.hpp"
#include "dualpeg/verify/report.hpp"
#include "support/command.hpp"
#include "support/data_dir.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"

namespace dualpeg::cli {
namespace {

// Without --derivations: the paper, then our own derivations checked by the
// same engine (derivations/states: issue 10's contact states and wedging).
const std::vector<std::string> kOwnDerivations = {"states"};

struct VerifyOptions {
  std::string derivations;  // "" = the paper (data_dir()/derivations) and kOwnDerivations
  std::string report, json, paper;
  long samples = 10000;
  int threads = 1;
};

// The model's lines (both tilts) against the printed ones at the default
// geometry of the mode; a fan over k for the three- and four-point modes.
verify::Figure section_figure(Mode m, const std::string& dir) {
  const Geometry g = default_geometry(m);
  const double xl = 1 / g.friction.mu;
  Plot p(fmt::format("§{} {}: model (solid) vs print (dashed)", mode_section(m), mode_name(m)));
  const std::vector<double> ks = mode_uses_k(m) ? std::vector<double>{0.25, 1, 4} : std::vector<double>{1};
  for (double k : ks) {
    const ForceRatios kq{k, 1};
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const SlidingLine L = mode_line(m, t, g, kq);
      p.line(-xl, xl, L.slope, L.intercept,
             fmt::format("model {} k={:g}", tilt_sign(t), k), "lw 2");
    }
    const auto pl = paper::printed_line(m, g, kq);
    p.line(-xl, xl, pl.slope, pl.intercept, fmt::format("print + k={:g}", k), "dt 2");
    p.line(-xl, xl, pl.slope, -pl.intercept, fmt::format("print - k={:g}", k), "dt 3");
  }
  p.vertical(-xl, "X = -1/mu", "lc rgb 'gray'");
  p.vertical(xl, "X = 1/mu", "lc rgb 'gray'");
  const std::string file = fmt::format("fig-{}.svg", mode_section(m));
  // A name of ours in the user's folder: never followed (output.hpp).
  p.render((std::filesystem::path(dir) / file).string(), PlotFormat::Svg, Naming::Derived);
  return {file, fmt::format("§{} {} at the default geometry (mu = {:g}, l = {:g}, Sp = {:g}): the "
                            "model's two tilt lines and the printed line with its mirror",
                            mode_section(m), mode_name(m), g.friction.mu, g.l, g.sp)};
}

// The report's own file in the --report folder.
std::string report_file(const VerifyOptions& o) { return (std::filesystem::path(o.report) / "REPORT.md").string(); }

void run(const VerifyOptions& o) {
  // Destinations first (output.hpp): a bad --report or --json is exit 2, early,
  // and none may be a file the run reads.
  if (!o.report.empty()) prepare_output_directory(o.report, "--report");
  const std::filesystem::path paper_dir = data_dir() / "derivations";
  OutputPlan plan;
  plan.add_input("--paper", o.paper);
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(o.derivations.empty() ? paper_dir : std::filesystem::path(o.derivations), ec))
    if (entry.path().extension() == ".toml") plan.add_input("--derivations", entry.path().string());
  plan.add("--json", o.json);
  if (!o.report.empty()) plan.add("--report", report_file(o), Naming::Derived);
  plan.check();
  const verify::Derivation d = verify::load_derivation_folder(
      o.derivations.empty() ? paper_dir.string() : o.derivations);
  // Our own derivations, read (and so validated) before any work as well.
  std::vector<std::pair<std::string, verify::Derivation>> own;
  if (o.derivations.empty())
    for (const auto& name : kOwnDerivations) {
      const std::string dir = (paper_dir / name).string();
      own.emplace_back("derivations/" + name, verify::load_derivation_folder(dir));
    }
  const auto& files = d.files;
  // The paper's text is read before any work, so that a bad path costs nothing.
  std::vector<verify::DisplayEquation> equations, formulas;
  if (!o.paper.empty()) {
    const std::string text = read_file(o.paper);
    equations = verify::display_equations(text, o.paper);
    formulas = verify::inline_math(text);
  }
  verify::CheckReport rep = verify::check(files);
  rep.title = d.paper.title;
  rep.authors = d.paper.authors;
  if (!o.paper.empty())
    rep.coverage = std::make_shared<verify::Coverage>(
        verify::coverage(equations, files, d.paper.not_checked, formulas));
  rep.numeric = verify::cross_check(files, rep, o.samples, verify::kCrossCheckSeed,
                                    o.threads);
  if (!o.report.empty()) {
    std::vector<verify::Figure> figs;
    for (const auto& f : files) {
      if (!f.mode || *f.mode == Mode::OnePoint) continue;  // one-point: a vertical line only
      const Mode m = *f.mode;
      try {
        figs.push_back(section_figure(m, o.report));
      } catch (const std::exception& e) {
        std::cerr << fmt::format("dualpeg: figure for §{} not drawn: {}\n", mode_section(m),
                                 e.what());
      }
    }
    write_output(report_file(o), printable_text(verify::report_markdown(rep, files, figs)), Naming::Derived);
  }
  // Each own derivation: its verdicts (it has no mode of lib's, so no
  // numeric cross-check of closed lines, and no figures).
  std::vector<std::pair<std::string, verify::CheckReport>> own_reports;
  for (const auto& [name, od] : own) {
    verify::CheckReport r = verify::check(od.files);
    r.title = od.paper.title;
    r.authors = od.paper.authors;
    own_reports.emplace_back(name, std::move(r));
  }
  if (!o.json.empty()) {
    nlohmann::json j = verify::to_json(rep);
    if (!own_reports.empty()) {
      j["derivations"] = nlohmann::json::array();
      for (const auto& [name, r] : own_reports) {
        nlohmann::json one = verify::to_json(r);
        one["path"] = name;
        j["derivations"].push_back(std::move(one));
      }
    }
    write_output(o.json, j.dump(2) + "\n");
  }
  if (!is_standard_output(o.json)) {
    // The texts of the derivation files reach the terminal escaped.
    std::cout << printable_text(verify::summary_text(rep));
    for (const auto& [name, r] : own_reports)
      std::cout << printable_text(fmt::format("\n{} ({}):\n", r.title, name) + verify::summary_text(r));
  }
}

void add_verify(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  auto* cmd = app.add_subcommand(
      "verify", "Check the paper's derivation step by step against the contact model");
  cmd->add_option("--derivations", o->derivations,
                  "Directory of derivation files (paper.toml + *.toml); default: the paper, then "
                  "our own derivations/states");
  cmd->add_option("--report", o->report, "Write DIR/REPORT.md and its figures");
  cmd->add_option("--paper", o->paper,
                  "The paper's text ($$...$$ display math): report which equations the steps "
                  "check");
  cmd->add_option("--json", o->json, "Write the verdicts as JSON to FILE (- = stdout)");
  cmd->add_option_function<std::string>(
         "--samples", [o](const std::string& s) { o->samples = static_cast<long>(parse_samples(s, "--samples", 1, 10000000)); },
         "Random geometries of the numeric cross-check, 1 to 10000000 (default 10000)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--threads",
         [o](const std::string& s) { o->threads = static_cast<int>(parse_count(s, "--threads", 1, 256)); },
         "Threads of the numeric cross-check, 1 to 256 (same result for any)")
      ->type_name("N");
  cmd->callback([o] { run(*o); });
}

}  // namespace

DUALPEG_COMMAND(add_verify);

}  // namespace dualpeg::cli
