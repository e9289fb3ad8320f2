// dualpeg tolerance — how often does a batch of real parts not enter, jam or
// wedge? Draws samples of a study file (tolerance_study.hpp), evaluates each by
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
#include <fmt/format.h>
#include <iostream>
#include <set>
#include <unistd.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/tolerance_insertion.hpp"
#include "support/command.hpp"
#include "support/json.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"
#include "support/progress.hpp"
#include "tolerance_study.hpp"

namespace dualpeg::cli {
namespace {

constexpr std::string_view kPartialFormat = "dualpeg-tolerance-partial";

struct ToleranceOptions {
  std::string study;
  std::optional<std::uint64_t> samples, seed;
  int threads = 1;
  std::string shard, json, csv, svg, png;
  std::vector<std::string> parts;  // merge
};

// "I/N" → (I, N).
std::pair<std::uint64_t, std::uint64_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto whole = [&](std::string_view s) -> std::optional<std::uint64_t> {
    if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string_view::npos)
      return std::nullopt;
    return std::stoull(std::string(s));
  };
  if (slash == std::string::npos)
    throw InputError(fmt::format("--shard must be I/N with 0 <= I < N (got '{}')", text));
  const auto i = whole(std::string_view(text).substr(0, slash));
  const auto n = whole(std::string_view(text).substr(slash + 1));
  if (!i || !n || *n == 0 || *i >= *n || *n > (std::uint64_t{1} << 32))
    throw InputError(fmt::format("--shard must be I/N with 0 <= I < N <= 2^32 (got '{}')", text));
  return {*i, *n};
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

void run_study(const ToleranceOptions& o) {
  if (o.study.empty()) throw InputError("tolerance: give a study file (or: tolerance merge PARTS...)");
  const std::string text = read_file(o.study);
  const Study st = parse_study_toml(text, o.study);
  const std::uint64_t samples = o.samples.value_or(st.samples), seed = o.seed.value_or(st.seed);
  if (samples == 0) throw InputError("--samples must be >= 1");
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
    const nlohmann::json part = {{"format", kPartialFormat},
                                 {"version", 1},
                                 {"study_source", o.study},
                                 {"study_toml", text},
                                 {"samples", samples},
                                 {"seed", seed},
                                 {"shard_count", shard->second},
                                 {"shards", {shard->first}},
                                 {"tally", tally_json(t)}};
    write_output(o.json, part.dump() + "\n");
    if (!is_standard_output(o.json))
      std::cerr << fmt::format("dualpeg: shard {}/{}: samples [{}, {}) written to {}\n",
                               shard->first, shard->second, range.first, range.end, echo(o.json, 200));
    return;
  }
  write_report(st, samples, seed, t, o);
}

void merge_parts(const ToleranceOptions& o) {
  if (o.parts.empty()) throw InputError("tolerance merge: give the partial results to merge");
  std::optional<Study> st;
  std::string text, source;
  std::uint64_t samples = 0, seed = 0, count = 0;
  std::set<std::uint64_t> seen;
  std::optional<Tally> total;
  for (const auto& path : o.parts) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_file(path));
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(fmt::format("{}: not JSON: {}", path, e.what()));
    }
    try {
      if (!j.is_object() || !j.contains("format") || j.at("format") != kPartialFormat ||
          !j.contains("version") || j.at("version") != 1)
        throw InputError(fmt::format("{}: not a dualpeg tolerance partial (format {} version 1)",
                                     path, kPartialFormat));
      const auto this_text = j.at("study_toml").get<std::string>();
      const auto this_samples = j.at("samples").get<std::uint64_t>();
      const auto this_seed = j.at("seed").get<std::uint64_t>();
      const auto this_count = j.at("shard_count").get<std::uint64_t>();
      if (!st) {
        text = this_text, samples = this_samples, seed = this_seed, count = this_count;
        source = j.at("study_source").get<std::string>();
        st = parse_study_toml(text, source);
      } else if (this_text != text || this_samples != samples || this_seed != seed ||
                 this_count != count) {
        throw InputError(fmt::format(
            "{}: belongs to another run (study, samples, seed or shard count differ from {})", path,
            o.parts.front()));
      }
      for (const auto& i : j.at("shards")) {
        const auto k = i.get<std::uint64_t>();
        if (k >= count) throw InputError(fmt::format("{}: shard {} out of 0..{}", path, k, count - 1));
        if (!seen.insert(k).second)
          throw InputError(fmt::format("{}: shard {}/{} is given twice", path, k, count));
      }
      Tally t = tally_from_json(j.at("tally"), *st, path);
      if (!total) total = std::move(t);
      else total->merge(t);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}: not a tolerance partial: {}", path, e.what()));
    }
  }
  if (seen.size() != count) {
    std::string missing;
    for (std::uint64_t k = 0; k < count && missing.size() < 200; ++k)
      if (!seen.count(k)) missing += fmt::format("{}{}", missing.empty() ? "" : ", ", k);
    throw InputError(fmt::format("tolerance merge: missing shards of {}: {}", count, missing));
  }
  if (total->samples != samples)
    throw InputError(fmt::format("tolerance merge: the shards hold {} samples, the run has {}",
                                 total->samples, samples));
  check_outputs(o, *st);
  write_report(*st, samples, seed, *total, o);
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
  cmd->add_option("study", o->study, "study file (TOML; README 'How often will it jam?')")
      ->type_name("STUDY.toml");
  cmd->add_option_function<std::string>(
         "--samples", [o](const std::string& v) { o->samples = parse_uint64(v, "--samples"); },
         "number of samples (default: the study's)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--seed", [o](const std::string& v) { o->seed = parse_uint64(v, "--seed"); },
         "seed of the random stream, 0 to 2^64-1 (default: the study's)")
      ->type_name("S");
  cmd->add_option_function<std::string>(
         "--threads",
         [o](const std::string& v) { o->threads = static_cast<int>(parse_count(v, "--threads", 1, 1024)); },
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
