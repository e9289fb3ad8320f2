// dualpeg classify — does a measured wrench (Fx, Fz, M) slide or jam?
// The wrench is normalised to (X, Y) = (Fx/Fz, M/(r·Fz)) and placed in the
// mode's jamming diagram (Whitney's reading, DESIGN.md): inside the slide
// region it slides, outside it jams, within --tol of an edge it is on the
// boundary. The margin is the signed distance to the nearest edge, > 0 inside.
#include <fmt/format.h>
#include <iostream>

#include "dualpeg/diagram.hpp"
#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "support/command.hpp"
#include "support/json.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/parts_mode.hpp"
#include "support/wedging_report.hpp"
#include "support/wrench_csv.hpp"

namespace dualpeg::cli {
namespace {

struct ClassifyOptions {
  ModeOptions mode;
  GeometryOptions geometry;
  RatioOptions ratios;
  std::string k_range, q_range, mu_range;  // envelope.hpp: the guaranteed region
  std::string wrench, csv, out = "-", json;
  double tolerance = 1e-9;
};

Eigen::Vector3d parse_wrench(const std::string& text) {
  const auto parts = split_fields(text);
  if (parts.size() != 3)
    throw InputError(fmt::format("--wrench must be FX,FZ,M (three numbers), got '{}'", text));
  return {parse_number(parts[0], "--wrench FX"), parse_number(parts[1], "--wrench FZ"),
          parse_number(parts[2], "--wrench M")};
}

std::string margin_text(const Verdict& v) {
  return v.margin ? fmt::format("{:.10g}", *v.margin) : "";
}

std::string describe(const Verdict& v) {
  if (v.status == Status::NoInsertionForce) return "no-insertion-force (Fz <= 0: not classified)";
  if (!v.margin) return fmt::format("jam (X = {:.6g}, Y = {:.6g}; the slide region is empty)", v.x, v.y);
  return fmt::format("{} (X = {:.6g}, Y = {:.6g}, margin {:+.6g})", status_name(v.status), v.x, v.y,
                     *v.margin);
}

// Classifies every row of a wrench CSV. Rows that do not parse are reported on
// stderr and marked "invalid"; the others are still classified.
std::string classify_csv(const std::string& path, const Region& region, double r, double tol) {
  std::string out = "fx,fz,m,x,y,status,margin\n";
  int invalid = 0;
  for (const auto& row : parse_wrench_csv(read_file(path), path)) {
    if (!row.error.empty()) {
      std::cerr << fmt::format("dualpeg: {}:{}: {}\n", path, row.line, row.error);
      ++invalid;
      out += fmt::format("{},,,invalid,\n", row.text);
      continue;
    }
    const auto& w = row.wrench;
    const Verdict v = classify(region, r, w, tol);
    if (v.status == Status::NoInsertionForce)
      std::cerr << fmt::format("dualpeg: {}:{}: fz = {} <= 0: no insertion force, not classified\n",
                               path, row.line, w(1));
    out += v.status == Status::NoInsertionForce
               ? fmt::format("{},{},{},,,{},\n", w(0), w(1), w(2), status_name(v.status))
               : fmt::format("{},{},{},{:.10g},{:.10g},{},{}\n", w(0), w(1), w(2), v.x, v.y,
                             status_name(v.status), margin_text(v));
  }
  if (invalid > 0) std::cerr << fmt::format("dualpeg: {} row(s) of {} could not be read\n", invalid, path);
  return out;
}

void add_classify(CLI::App& app) {
  auto o = std::make_shared<ClassifyOptions>();
  auto* cmd = app.add_subcommand("classify", "does a wrench (Fx, Fz, M) slide or jam?");
  add_mode_options(*cmd, o->mode);
  add_geometry_options(*cmd, o->geometry);
  add_ratio_options(*cmd, o->ratios);
  auto* wrench = cmd->add_option("--wrench", o->wrench, "the wrench at O: FX,FZ,M")->type_name("FX,FZ,M");
  auto* csv = cmd->add_option("--csv", o->csv, "classify every row of a CSV (columns fx,fz,m)")->type_name("FILE");
  wrench->excludes(csv);
  cmd->add_option("--out", o->out, "where the classified CSV goes (default stdout)")->type_name("FILE|-");
  cmd->add_option("--json", o->json, "write the verdict on --wrench as JSON")->type_name("FILE|-");
  cmd->add_option_function<std::string>(
         "--tol",
         [o](const std::string& text) {
           o->tolerance = parse_number(text, "--tol");
           if (o->tolerance < 0) throw InputError(fmt::format("--tol must be >= 0 (got '{}')", text));
         },
         "boundary tolerance in (X, Y) units (default 1e-9)")
      ->type_name("TOL");
  // Ranges instead of single ratios: classify against the guaranteed region
  // (slides for every admissible k, q, mu; envelope.hpp), margin included.
  auto* k_range = cmd->add_option("--k-range", o->k_range, "classify against the region guaranteed for all k in LO:HI")
                      ->type_name("LO:HI");
  auto* q_range = cmd->add_option("--q-range", o->q_range, "with --k-range: q in LO:HI (four-point)")
                      ->type_name("LO:HI");
  auto* mu_range = cmd->add_option("--mu-range", o->mu_range, "with --k-range: mu in LO:HI")
                       ->type_name("LO:HI");
  q_range->needs(k_range);
  mu_range->needs(k_range);
  for (const char* single : {"--k", "--q"})
    if (auto* opt = cmd->get_option_no_throw(single)) k_range->excludes(opt);
  cmd->callback([o] {
    if (o->wrench.empty() && o->csv.empty()) throw InputError("give --wrench FX,FZ,M or --csv FILE");
    const ResolvedParts parts = resolve_mode_and_parts(o->mode, o->geometry);
    const Mode mode = parts.mode;
    const Geometry g = parts.g;
    Region region;
    Geometry wedge_g = g;  // wedging at the largest friction the options allow
    if (!o->k_range.empty()) {
      ParameterBox box;
      box.k = parse_range(o->k_range, "--k-range", RangeKind::ForceRatio);
      if (!o->q_range.empty()) box.q = parse_range(o->q_range, "--q-range", RangeKind::ForceRatio);
      if (!o->mu_range.empty()) box.mu = parse_range(o->mu_range, "--mu-range", RangeKind::Friction);
      if (box.mu) wedge_g.mu = box.mu->hi;
      region = guaranteed_region(mode, g, box).region;
    } else {
      region = jamming_region(mode, g, resolve_ratios(o->ratios));
    }
    const ModeWedging wedging = parts.exact_wedging && wedge_g.mu == g.mu
                                    ? *parts.exact_wedging  // the parts' exact contacts
                                    : mode_wedging(mode, wedge_g);
    if (!o->csv.empty()) {
      if (wedging.possible())
        std::cerr << "dualpeg: " << wedging_words(wedging, true) << "\n";
      write_output(o->out, classify_csv(o->csv, region, g.r(), o->tolerance));
      return;
    }
    const Eigen::Vector3d w = parse_wrench(o->wrench);
    const Verdict v = classify(region, g.r(), w, o->tolerance);
    if (!o->json.empty()) {
      nlohmann::json j = {{"mode", mode_name(mode)},
                          {"wrench", {w(0), w(1), w(2)}},
                          {"status", status_name(v.status)}};
      if (v.status != Status::NoInsertionForce) j["x"] = v.x, j["y"] = v.y;
      j["margin"] = v.margin ? nlohmann::json(*v.margin) : nlohmann::json(nullptr);
      j["wedging"] = wedging_json(wedging);
      j["wedging"]["mu"] = wedge_g.mu;
      if (parts.exact_wedging && wedge_g.mu == g.mu) j["wedging"]["contacts"] = "exact";
      write_output(o->json, j.dump(2) + "\n");
    }
    if (o->json != "-")
      std::cout << describe(v) << "; " << wedging_words(wedging, v.status == Status::Slide) << "\n";
  });
}
DUALPEG_COMMAND(add_classify);

}  // namespace
}  // namespace dualpeg::cli
