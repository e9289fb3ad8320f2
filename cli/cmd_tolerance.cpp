// dualpeg tolerance — how often does a batch of real parts not enter, jam or
// wedge? Draws samples of a study file (dualpeg/io/tolerance_study.hpp), evaluates each by
// the exact kinematics (lib: tolerance.hpp) and reports outcome probabilities
// with Wilson 95 % intervals, the wedging-free depth and a sensitivity ranking.
//
//   dualpeg tolerance STUDY.toml [--samples N] [--seed S] [--threads N]
//                    [--json -|FILE] [--csv FILE] [--svg FILE] [--png FILE]
//   dualpeg tolerance STUDY.toml --shard I/N --json PART.json   (0 <= I < N)
//   dualpeg tolerance merge PART.json... [--json -|FILE] [--svg FILE] [--png FILE]
//
// A partial holds the study text, samples, seed, the shard numbers and the
// integer counts; merge adds the counts (exact) and writes the same report as
// one run, bit for bit. With a [compliance] each sample also runs the
// insertion (lib: tolerance_insertion.hpp); its verdicts and peak-force
// histogram (bins fixed by the study) are counts too.
#include <algorithm>
#include <fmt/format.h>
#include <iostream>
#include <unistd.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/files.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/tolerance_run.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/tolerance_insertion.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"
#include "support/progress.hpp"

namespace dualpeg::cli {
namespace {

struct ToleranceOptions {
  std::string study;
  std::optional<std::uint64_t> samples, seed;
  int threads = 1;
  std::string shard, json, csv, svg, png;
  std::vector<std::string> parts;  // merge
};

// "I/N" → (I, N), each read by the number grammar (parse.hpp: parse_whole).
std::pair<std::uint64_t, std::uint64_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError(fmt::format("--shard must be I/N with 0 <= I < N <= 2^32 (got '{}')", echo(text)));
  const std::uint64_t n = parse_whole(text.substr(slash + 1), "--shard N", 1, kMaxShards);
  return {parse_whole(text.substr(0, slash), "--shard I", 0, n - 1), n};
}

std::string csv_header(const Study& st) {
  std::string h = "index";
  for (int k = 0; k < kInputs; ++k) h += fmt::format(",{}", input_key(static_cast<Input>(k)));
  h += ",outcome,no_entry,two_point_depth,sites,can_wedge,wedging_free_depth";
  return h + (st.compliance ? ",insertion,peak_force,insertion_depth\n" : "\n");
}

std::string csv_row(std::uint64_t i, const SampleInputs& in, const SampleResult& r) {
  std::string row = fmt::format("{}", i);
  for (double v : in.value) row += fmt::format(",{:.17g}", v);
  row += fmt::format(",{},{},", outcome_name(r.outcome),
                     r.no_entry == NoEntry::None ? "" : no_entry_name(r.no_entry));
  if (r.two_point) row += fmt::format("{:.17g}", r.depth);
  row += fmt::format(",{},{},", r.two_point ? site_names(r.active, "+") : "",
                     r.two_point ? (r.can_wedge ? "yes" : "no") : "");
  if (r.outcome != Outcome::DoesNotEnter) row += fmt::format("{:.17g}", r.wedging_free_depth);
  if (r.insertion) {
    row += fmt::format(",{},", verdict_name(r.insertion->verdict));
    if (r.insertion->has_force())
      row += fmt::format("{:.17g},{:.17g}", r.insertion->peak_force, r.insertion->depth);
    else
      row += ",";
  }
  return row + "\n";
}

// The figures beside the first (sibling_path): the depth histogram, and with
// a compliance the peak-force histogram.
std::vector<std::string> figure_suffixes(const Study& st) {
  if (st.compliance) return {"-depth", "-force"};
  return {"-depth"};
}

// Every destination of a run, checked before the work: no partial output,
// and none over the study or a part being merged.
void check_outputs(const ToleranceOptions& o, const Study& st) {
  // The first figure draws a curve per input with spread: with none there is
  // nothing to draw (every sample is the same parts: the outcome is certain).
  const bool spread = std::any_of(st.inputs.begin(), st.inputs.end(), [](const auto& d) { return d.spread(); });
  for (const auto& [flag, path] : {std::pair{"--svg", &o.svg}, {"--png", &o.png}})
    if (!path->empty() && !spread)
      throw InputError(fmt::format("{}: every input of the study is fixed, so there is no failure rate by "
                                   "input decile to draw (every sample is the same; give an input a "
                                   "spread, or leave out {})",
                                   flag, flag));
  OutputPlan plan;
  plan.add_input("the study", o.study);
  for (const auto& part : o.parts) plan.add_input("the part", part);
  plan.add("--json", o.json);
  plan.add("--csv", o.csv);
  plan.add_plot_set("--svg", o.svg, PlotFormat::Svg, figure_suffixes(st));
  plan.add_plot_set("--png", o.png, PlotFormat::Png, figure_suffixes(st));
  plan.check();
}

// A histogram of equal bins over [0, range] as the outline of its bars.
std::vector<Eigen::Vector2d> histogram_steps(const std::vector<std::uint64_t>& h, double range) {
  const double w = range / static_cast<double>(h.size());
  std::vector<Eigen::Vector2d> pts{{0.0, 0.0}};
  for (std::size_t b = 0; b < h.size(); ++b) {
    const double y = static_cast<double>(h[b]);
    pts.emplace_back(w * static_cast<double>(b), y);
    pts.emplace_back(w * static_cast<double>(b + 1), y);
  }
  pts.emplace_back(range, 0.0);
  return pts;
}

// Figures: the failure rate in each decile of every input with spread (one
// curve per input, x = the decile's middle percentile; with a compliance the
// insertion's failure rate), the histogram of the two-point depth (wedging /
// not wedging) to PATH-depth.EXT, and with a compliance the histogram of the
// peak insertion force to PATH-force.EXT.
void render_figures(const Study& st, const Tally& t, const Summary& s, const std::string& path,
                    PlotFormat format) {
  const bool insertion = st.compliance.has_value();
  Plot rates(insertion ? "Insertion failure rate (does not enter, jammed, wedged) by input decile"
                       : "Failure rate (does not enter, jams, wedges) by input decile");
  rates.set_axis_labels("percentile of the input's own distribution", "failure rate");
  for (const auto& in : s.sensitivity) {
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t b = 0; b < in.bins.size(); ++b) {
      const auto& bin = in.bins[b];
      if (!bin.samples) continue;
      const auto fail = insertion ? insertion_failures(bin.verdicts) : outcome_failures(bin.outcomes);
      pts.emplace_back(10.0 * static_cast<double>(b) + 5.0,
                       static_cast<double>(fail) / static_cast<double>(bin.samples));
    }
    rates.curve(pts, std::string(input_key(in.input)));
  }
  rates.render(path, format);

  Plot depth("Depth at which two-point contact forms");
  depth.set_axis_labels("depth", "samples per bin");
  depth.curve(histogram_steps(t.depth_wedges, st.depth_range()), "can wedge");
  depth.curve(histogram_steps(t.depth_no_wedge, st.depth_range()), "cannot wedge");
  depth.render(sibling_path(path, figure_suffixes(st)[0]), format, Naming::Derived);

  if (!st.compliance) return;
  const double top = st.compliance->force_max;
  Plot force(fmt::format("Peak insertion force ({} samples{})", t.forces,
                         t.peak_force_over ? fmt::format("; {} above {:g} not drawn", t.peak_force_over, top)
                                           : std::string()));
  force.set_axis_labels("peak insertion force F_z", "samples per bin");
  force.curve(histogram_steps(t.peak_force, top), "inserted, jammed or wedged");
  force.render(sibling_path(path, figure_suffixes(st)[1]), format, Naming::Derived);
}

void write_report(const Study& st, std::uint64_t samples, std::uint64_t seed, const Tally& t,
                  const ToleranceOptions& o) {
  const Summary s = summarise(st, t);
  if (!o.svg.empty()) render_figures(st, t, s, o.svg, PlotFormat::Svg);
  if (!o.png.empty()) render_figures(st, t, s, o.png, PlotFormat::Png);
  if (!o.json.empty()) write_output(o.json, report_json(st, samples, seed, t, s).dump(2) + "\n");
  if (!is_standard_output(o.json)) std::cout << report_text(st, samples, seed, t, s);
}

// A study of a row of pegs (lib: tolerance_rows.hpp): run whole, the report
// as JSON and text; what rows do not have yet is refused before the work.
void run_row_study(const ToleranceOptions& o, const RowStudy& st) {
  for (const auto& [flag, given] : {std::pair{"--shard", !o.shard.empty()}, {"--csv", !o.csv.empty()},
                                    {"--svg", !o.svg.empty()}, {"--png", !o.png.empty()}})
    if (given)
      throw InputError(fmt::format("{}: not yet available for a study of a row of pegs ([[peg]] entries); "
                                   "it runs whole, its report on stdout and to --json",
                                   flag));
  OutputPlan plan;
  plan.add_input("the study", o.study);
  plan.add("--json", o.json);
  plan.check();
  const std::uint64_t samples = o.samples.value_or(st.samples), seed = o.seed.value_or(st.seed);
  const RowTally t = run(st, seed, 0, samples, o.threads, progress_bar());
  const RowSummary s = summarise(st, t);
  if (!o.json.empty()) write_output(o.json, row_report_json(st, samples, seed, t, s).dump(2) + "\n");
  if (!is_standard_output(o.json)) std::cout << row_report_text(st, samples, seed, t, s);
}

void run_study(const ToleranceOptions& o) {
  if (o.study.empty()) throw InputError("tolerance: give a study file (or: tolerance merge PARTS...)");
  const std::string text = read_file(o.study);
  const AnyStudy any = parse_any_study_toml(text, o.study);
  if (const auto* row = std::get_if<RowStudy>(&any)) return run_row_study(o, *row);
  const Study& st = std::get<Study>(any);
  // Both in range already: --samples by parse_samples, the file's by its reader.
  const std::uint64_t samples = o.samples.value_or(st.samples), seed = o.seed.value_or(st.seed);
  IndexRange range{0, samples};
  std::optional<std::pair<std::uint64_t, std::uint64_t>> shard;
  if (!o.shard.empty()) {
    shard = parse_shard(o.shard);
    if (o.json.empty())
      throw InputError("--shard writes a partial result: give --json PART.json (or - for stdout)");
    if (!o.svg.empty() || !o.png.empty())
      throw InputError("--shard writes a partial result; draw figures after 'tolerance merge'");
    range = shard_range(samples, shard->first, shard->second);
  }
  check_outputs(o, st);
  std::string csv;
  EachSample each;
  if (!o.csv.empty()) {
    csv = csv_header(st);
    each = [&csv](std::uint64_t i, const SampleInputs& in, const SampleResult& r) {
      csv += csv_row(i, in, r);
    };
  }
  const Tally t = run(st, seed, range.first, range.end, o.threads, progress_bar(), each,
                      st.compliance ? insertion_model() : InsertionModel{});
  if (!o.csv.empty()) write_output(o.csv, csv);
  if (shard) {
    const Partial part{o.study, text, st, samples, seed, shard->second, {shard->first}, t};
    write_output(o.json, partial_json(part).dump() + "\n");
    if (!is_standard_output(o.json))
      std::cerr << fmt::format("dualpeg: shard {}/{}: samples [{}, {}) written to {}\n",
                               shard->first, shard->second, range.first, range.end, echo(o.json, 200));
    return;
  }
  write_report(st, samples, seed, t, o);
}

void merge_parts(const ToleranceOptions& o) {
  const Partial run = merge_partials(o.parts, [&o](std::size_t k) { return read_file(o.parts[k]); });
  check_outputs(o, run.study);
  write_report(run.study, run.samples, run.seed, run.tally, o);
}

void add_output_options(CLI::App& cmd, ToleranceOptions& o) {
  cmd.add_option("--json", o.json, "the report as JSON (with --shard: the partial result)")
      ->type_name("FILE|-");
  cmd.add_option("--svg", o.svg,
                 "figures: failure rate by input decile; FILE-depth.svg: depth histogram; "
                 "FILE-force.svg: peak-force histogram (with a compliance)")
      ->type_name("FILE");
  cmd.add_option("--png", o.png, "the same figures as PNG")->type_name("FILE");
}

void add_tolerance(CLI::App& app) {
  auto o = std::make_shared<ToleranceOptions>();
  auto* cmd = app.add_subcommand(
      "tolerance", "probability that a batch of real parts does not enter, jams or wedges");
  cmd->add_option("study", o->study, "study file (TOML; docs/tolerance.md)")
      ->type_name("STUDY.toml");
  cmd->add_option_function<std::string>(
         "--samples", [o](const std::string& v) { o->samples = parse_samples(v, "--samples"); },
         "number of samples, 1 to 2^53 (default: the study's)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--seed", [o](const std::string& v) { o->seed = parse_uint64(v, "--seed"); },
         "seed of the random stream, 0 to 2^64-1 (default: the study's)")
      ->type_name("S");
  cmd->add_option_function<std::string>(
         "--threads",
         [o](const std::string& v) { o->threads = static_cast<int>(parse_count(v, "--threads", 1, kMaxThreads)); },
         "threads, 1 to 1024 (default 1; the result does not depend on it)")
      ->type_name("N");
  cmd->add_option("--shard", o->shard, "run piece I of N (0 <= I < N) and write a partial result")
      ->type_name("I/N");
  cmd->add_option("--csv", o->csv, "one row per sample: inputs, outcome, state, depths")
      ->type_name("FILE");
  add_output_options(*cmd, *o);

  auto* merge = cmd->add_subcommand("merge", "combine partial results of --shard exactly");
  merge->add_option("parts", o->parts, "partial results")->type_name("PART.json")->required();
  add_output_options(*merge, *o);
  merge->callback([o] { merge_parts(*o); });
  cmd->callback([o, merge] {
    if (merge->parsed()) return;
    run_study(*o);
  });
}
DUALPEG_COMMAND(add_tolerance);

}  // namespace
}  // namespace dualpeg::cli
