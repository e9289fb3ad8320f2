// dualpeg._dualpeg — the pybind11 module behind `import dualpeg` (python/dualpeg/__init__.py).
//
// A thin layer over the libraries: every number comes from lib's model
// (dualpeg::model), the envelope from dualpeg::solvers, the check of the paper
// from dualpeg::verify. Arrays cross the boundary as numpy float64 arrays
// (real ones only: real_array); vectorised calls run their loop in C++ with
// the GIL released, and long calls stay open to Ctrl-C (interruptible).
//
// Errors: InputError → ValueError, SolverError → RuntimeError, with the
// library's message — the same text the CLI prints after "dualpeg: " but for
// the field (errors.hpp): the CLI spells it as its flag, Python as its keyword
// (kKeywordSpelling); the CLI's own option parsing aside.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <type_traits>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>

#include "dualpeg/cancel.hpp"
#include "dualpeg/classifier.hpp"
#include "dualpeg/diagram.hpp"
#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/design.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/io/design_json.hpp"
#include "dualpeg/io/files.hpp"
#include "dualpeg/io/geometry_file.hpp"
#include "dualpeg/io/insertion_json.hpp"
#include "dualpeg/io/row_diagram_run.hpp"
#include "dualpeg/io/states_run.hpp"
#include "dualpeg/io/tolerance_run.hpp"
#include "dualpeg/io/wedge_run.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/sensor.hpp"
#include "dualpeg/tolerance.hpp"
#include "dualpeg/verify/numeric.hpp"
#include "dualpeg/verify/report.hpp"

namespace py = pybind11;
using namespace dualpeg;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Python's spelling of the library's fields (errors.hpp): the keyword argument,
// with the item where the keyword takes a tuple or a dict. The exception
// translator shows every InputError with it.
constexpr FieldSpelling kKeywordSpelling[] = {
    // design.hpp's kDesignFields (design())
    {"error_box", "error_box"},
    {"error_box.eps", "error_box[0]"},
    {"error_box.theta", "error_box[1]"},
    {"mu_range", "mu_range"},
    {"bounds.kx", "bounds['kx']"},
    {"bounds.ktheta", "bounds['ktheta']"},
    {"bounds.lc", "bounds['lc']"},
    {"box_points", "box_points"},
    {"mu_points", "mu_points"},
    {"objective", "objective"},
    {"reference_points", "reference_points"},
    {"global_evaluations", "global_evaluations"},
    {"local_evaluations", "local_evaluations"},
    {"ipopt_iterations", "max_iterations"},
    // insertion.hpp's validate (insert())
    {"error.eps0", "error[0]"},
    {"depth_max", "depth_max"},
    // geometry.hpp's check_mode_condition (diagram())
    {"any_spacing", "any_spacing=True"},
};

// An array argument of real numbers as float64: an integer or float array (or
// what numpy makes one of); a complex, bool, string or object array is
// refused naming `what` (numpy's cast would drop the imaginary part with a
// mere warning, or read strings as numbers).
Array real_array(const py::object& given, const std::string& what) {
  const py::array a = py::array::ensure(given);
  if (!a) throw InputError(fmt::format("{} must be an array of real numbers", what));
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'f')
    throw InputError(fmt::format("{} must be an array of real numbers (got dtype {})", what,
                                 py::str(a.dtype()).cast<std::string>()));
  return Array::ensure(a);
}

// A Python int as T for lib's own range check; one beyond T's range is beyond
// every count's range too, refused here naming the keyword.
template <class T>
T count_of(const py::int_& given, const char* what) {
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(given.ptr(), &overflow);
  if (overflow != 0 || v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max())
    throw InputError(fmt::format("{} = {} is out of range", what, py::repr(given).cast<std::string>()));
  return static_cast<T>(v);
}

// Runs a long computation with the GIL released and Ctrl-C live: lib's loops
// poll the check (cancel.hpp), which takes the GIL and runs Python's signal
// handlers; when one raises (KeyboardInterrupt) the loop stops with Cancelled
// and that Python exception is raised here.
template <class F>
auto interruptible(F&& compute) {
  const CancelScope scope([] {
    const py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  });
  try {
    const py::gil_scoped_release release;
    return compute();
  } catch (const Cancelled&) {
    throw py::error_already_set();
  }
}

// A slide region together with the moment normaliser r of its geometry, so
// that classify(region, wrenches) needs nothing else.
struct PyRegion {
  Region region;
  double r = 1;
};

struct PyDiagram {
  std::optional<Mode> mode;          // none for a row's state that is not a paper mode
  std::optional<Geometry> geometry;  // none for parts (a row)
  ForceRatios ratios;
  std::vector<SlidingLine> lines;  // tilt +, tilt −
  PyRegion region;
  std::optional<std::string> state;                         // parts: the state's text
  std::optional<std::vector<std::vector<std::string>>> sites;  // parts: each tilt's line's sites
};

Array vertices_array(const Region& region) {
  Array out({static_cast<py::ssize_t>(region.vertices.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < region.vertices.size(); ++i) {
    a(i, 0) = region.vertices[i].x();
    a(i, 1) = region.vertices[i].y();
  }
  return out;
}

Array half_planes_array(const Region& region) {
  Array out({static_cast<py::ssize_t>(region.half_planes.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < region.half_planes.size(); ++i) {
    a(i, 0) = region.half_planes[i].a.x();
    a(i, 1) = region.half_planes[i].a.y();
    a(i, 2) = region.half_planes[i].b;
  }
  return out;
}

// One row per line: vertical, slope, intercept, x, x_min, x_max, jam_side
// (the columns of LINE_COLUMNS; slope and intercept NaN for a vertical line,
// x NaN for the others).
constexpr const char* kLineColumns[] = {"vertical", "slope", "intercept", "x",
                                        "x_min",    "x_max", "jam_side"};
Array lines_array(const std::vector<SlidingLine>& lines) {
  Array out({static_cast<py::ssize_t>(lines.size()), py::ssize_t{7}});
  auto a = out.mutable_unchecked<2>();
  const double nan = std::nan("");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const SlidingLine& L = lines[i];
    a(i, 0) = L.vertical ? 1 : 0;
    a(i, 1) = L.vertical ? nan : L.slope;
    a(i, 2) = L.vertical ? nan : L.intercept;
    a(i, 3) = L.vertical ? L.x : nan;
    a(i, 4) = L.vertical ? nan : L.x_min;
    a(i, 5) = L.vertical ? nan : L.x_max;
    a(i, 6) = L.jam_side;
  }
  return out;
}

Geometry make_geometry(double mu, double l, double sp, double sh, std::optional<double> d,
                       std::optional<double> r1, std::optional<double> r2) {
  if (d && (r1 || r2)) throw InputError("give either d or r1 and r2, not both");
  if (!d && !(r1 && r2)) throw InputError("missing d: give d (or both r1 and r2)");
  Geometry g({.r1 = d ? *d / 2 : *r1, .r2 = d ? *d / 2 : *r2, .sp = sp, .sh = sh}, {mu}, l);
  validate(g);
  return g;
}

// The geometry of a call: the given one or the mode's default, validated, and
// the mode's Sp/Sh condition unless any_spacing (as the CLI's resolve_geometry).
Geometry resolve(Mode m, const std::optional<Geometry>& given, bool any_spacing) {
  const Geometry g = given ? *given : default_geometry(m);
  validate(g);
  if (!any_spacing) check_mode_condition(g, m);
  return g;
}

// k, q: given only for a mode that has them (a ratio the mode does not have
// would be ignored: refused, as the CLI's --k/--q); default 1.
ForceRatios resolve_ratios(Mode m, std::optional<double> k, std::optional<double> q) {
  if (k && !mode_uses_k(m))
    throw InputError(fmt::format("k: {} contact has no force ratio k (only three- and four-point "
                                 "contact have)", mode_name(m)));
  if (q && !mode_uses_q(m))
    throw InputError(fmt::format("q: {} contact has no force ratio q (only four-point contact has)",
                                 mode_name(m)));
  return {k.value_or(1.0), q.value_or(1.0)};
}

PyDiagram diagram(const std::string& mode, const std::optional<Geometry>& geometry,
                  std::optional<double> k, std::optional<double> q, bool any_spacing) {
  const Mode m = parse_mode(mode);
  const Geometry g = resolve(m, geometry, any_spacing);
  const ForceRatios kq = resolve_ratios(m, k, q);
  validate(kq);
  return {m, g, kq, {mode_line(m, Tilt::Plus, g, kq), mode_line(m, Tilt::Minus, g, kq)},
          {jamming_region(m, g, kq), g.r()}, std::nullopt, std::nullopt};
}

// `dualpeg diagram --parts FILE --depth L` (io/row_diagram_run.hpp): the
// state a row reaches and its diagram; the caller (dualpeg.diagram) has
// checked the path and the depth's type.
PyDiagram row_diagram(const std::string& parts_path, double depth, const std::optional<std::string>& mode,
                      std::optional<double> k, std::optional<double> q, const std::string& tilt_sign) {
  if (tilt_sign != "+" && tilt_sign != "-")
    throw InputError(fmt::format("tilt_sign must be '+' or '-' (got '{}')", echo(tilt_sign, 40)));
  if (!(depth > 0)) throw InputError(fmt::format("depth must be > 0 (got {})", depth));
  io::RowDiagramAsk ask;
  if (mode && *mode != "auto") ask.mode = parse_mode(*mode);
  ask.k = k, ask.q = q;
  const io::RowDiagramRun run =
      io::row_diagram_run(io::read_parts_file(parts_path), depth, tilt_sign == "+" ? Tilt::Plus : Tilt::Minus, ask);
  const RowStateDiagram& d = run.diagram;
  const auto names = [](RowSiteSet set) {
    std::vector<std::string> out;
    for (int i = 0; i < kMaxRowSites; ++i)
      if ((set.bits >> i) & 1u) out.push_back(site_name(row_site_at(i)));
    return out;
  };
  return {d.mode, std::nullopt, run.kq, {d.plus, d.minus}, {d.region, d.r}, run.state_text,
          std::vector<std::vector<std::string>>{names(d.sites_plus), names(d.sites_minus)}};
}

// The vectorised classifier: one pass over an (N, 3) array of (Fx, Fz, M)
// through lib's Classifier (classifier.hpp: classify() with the edges
// precomputed), with the GIL released.
py::dict classify_many(const PyRegion& region, const Array& wrenches, double tolerance,
                       const py::object& out) {
  if (wrenches.ndim() != 2 || wrenches.shape(1) != 3)
    throw InputError("wrenches must be an (N, 3) array of (Fx, Fz, M)");
  if (!std::isfinite(tolerance) || tolerance < 0)
    throw InputError(fmt::format("tol must be a finite number >= 0 (got {})", tolerance));
  const Classifier judge(region.region, region.r, tolerance);
  const auto n = static_cast<std::size_t>(wrenches.shape(0));
  const auto pn = static_cast<py::ssize_t>(n);
  py::dict result;
  double *x = nullptr, *y = nullptr, *margin = nullptr;
  std::int8_t* status = nullptr;
  if (out.is_none()) {
    // One allocation holds all four outputs (x, y, margin as doubles, then the
    // status bytes), handed out as views.
    py::array_t<std::uint8_t> block(std::max<py::ssize_t>(pn * 25, 1));
    auto* doubles = reinterpret_cast<double*>(block.mutable_data());
    x = doubles, y = doubles + n, margin = doubles + 2 * n;
    status = reinterpret_cast<std::int8_t*>(block.mutable_data() + 24 * n);
    const auto view = [&](double* p) { return py::array_t<double>({pn}, {py::ssize_t{8}}, p, block); };
    result["status"] = py::array_t<std::int8_t>({pn}, {py::ssize_t{1}}, status, block);
    result["x"] = view(x);
    result["y"] = view(y);
    result["margin"] = view(margin);
  } else {
    // The caller's arrays (a previous result): written in place, so a loop over
    // blocks of a trace touches no new memory (fresh pages cost more than the
    // classification itself beyond about 10^4 wrenches).
    if (!py::isinstance<py::dict>(out))
      throw InputError("out must be the dict of a previous classify() (status, x, y, margin)");
    const py::dict given = out.cast<py::dict>();
    const auto take = [&](const char* key, auto* tag) {
      using T = std::remove_pointer_t<decltype(tag)>;
      if (!given.contains(key)) throw InputError(fmt::format("out has no '{}' array", key));
      py::array a = given[key].cast<py::array>();
      if (!py::isinstance<py::array_t<T>>(a) || a.ndim() != 1 || a.shape(0) != pn ||
          !(a.flags() & py::array::c_style) || !a.writeable())
        throw InputError(fmt::format("out['{}'] must be a writable contiguous {} array of length {}", key,
                                     std::is_same_v<T, double> ? "float64" : "int8", n));
      result[key] = a;
      return static_cast<T*>(a.mutable_data());
    };
    status = take("status", static_cast<std::int8_t*>(nullptr));
    x = take("x", static_cast<double*>(nullptr));
    y = take("y", static_cast<double*>(nullptr));
    margin = take("margin", static_cast<double*>(nullptr));
  }
  const double* w = wrenches.data();
  std::size_t done = 0;
  {
    py::gil_scoped_release release;
    done = judge.classify_all(n, w, status, x, y, margin);
  }
  if (done < n)
    throw InputError(fmt::format("wrenches row {}: ({}, {}, {}) must be finite", done, w[3 * done],
                                 w[3 * done + 1], w[3 * done + 2]));
  return result;
}

// One wrench through lib's scalar classify() (diagram.hpp), as the CLI's --wrench.
py::dict classify_one(const PyRegion& region, const std::array<double, 3>& w, double tolerance) {
  if (!std::isfinite(tolerance) || tolerance < 0)
    throw InputError(fmt::format("tol must be a finite number >= 0 (got {})", tolerance));
  const Verdict v = classify(region.region, region.r, Eigen::Vector3d(w[0], w[1], w[2]), tolerance);
  const double nan = std::nan("");
  const bool placed = v.status != Status::NoInsertionForce;
  py::dict out;
  out["status"] = std::string(status_name(v.status));
  out["x"] = placed ? v.x : nan;
  out["y"] = placed ? v.y : nan;
  out["margin"] = v.margin ? *v.margin : nan;
  return out;
}

Range to_range(const std::pair<double, double>& r, const char* what, RangeKind kind) {
  const Range range{r.first, r.second};
  validate(range, what, kind);
  return range;
}

py::dict envelope(const std::string& mode, const std::optional<Geometry>& geometry,
                  std::pair<double, double> k_range, std::optional<std::pair<double, double>> q_range,
                  std::optional<std::pair<double, double>> mu_range, const py::int_& samples_arg,
                  const std::string& solver, const std::string& nlopt_global,
                  const py::int_& max_iterations, bool any_spacing) {
  const int samples = count_of<int>(samples_arg, "samples");
  const Mode m = parse_mode(mode);
  const Geometry g = resolve(m, geometry, any_spacing);
  ParameterBox box;
  box.k = to_range(k_range, "k_range", RangeKind::ForceRatio);
  if (q_range) box.q = to_range(*q_range, "q_range", RangeKind::ForceRatio);
  if (mu_range) box.mu = to_range(*mu_range, "mu_range", RangeKind::Friction);
  // The command line's study (envelope.hpp: envelope_study), so the same
  // fallback; the references (the command's deviations) are left out.
  EnvelopeStudyOptions so;
  so.samples = samples;
  so.solvers = parse_envelope_solvers(solver, "solver");
  so.solve.nlopt_global = parse_nlopt_global(nlopt_global, "nlopt_global");
  so.solve.max_iterations = count_of<int>(max_iterations, "max_iterations");
  so.references = false;
  const EnvelopeProblem problem(m, g, box);
  const EnvelopeStudy study = interruptible([&] { return envelope_study(problem, so); });
  const Envelope& env = study.envelope();
  const GuaranteedRegion& gr = study.region;
  const WorstCase& worst = study.worst;
  const auto n = static_cast<py::ssize_t>(env.samples.size());
  const auto column = [&](auto get) {
    Array a(n);
    for (py::ssize_t i = 0; i < n; ++i) a.mutable_data()[i] = get(env.samples[i]);
    return a;
  };
  const auto at = [&](auto extremum) {
    py::dict d;
    d["k"] = column([&](const EnvelopeSample& s) { return extremum(s).at.k; });
    d["q"] = column([&](const EnvelopeSample& s) { return extremum(s).at.q; });
    d["mu"] = column([&](const EnvelopeSample& s) { return extremum(s).at.mu; });
    return d;
  };
  const auto upper_min = [](const EnvelopeSample& s) -> const Extremum& { return s.upper_min; };
  const auto upper_max = [](const EnvelopeSample& s) -> const Extremum& { return s.upper_max; };
  const auto lower_guard = [](const EnvelopeSample& s) -> const Extremum& { return s.lower_guard; };
  py::dict out;
  out["mode"] = std::string(mode_name(m));
  out["geometry"] = g;
  out["x_range"] = py::make_tuple(-env.x_limit, env.x_limit);
  out["x"] = column([](const EnvelopeSample& s) { return s.x; });
  out["upper_min"] = column([&](const EnvelopeSample& s) { return upper_min(s).value; });
  out["upper_min_at"] = at(upper_min);
  out["upper_max"] = column([&](const EnvelopeSample& s) { return upper_max(s).value; });
  out["upper_max_at"] = at(upper_max);
  out["lower_guard"] = column([&](const EnvelopeSample& s) { return lower_guard(s).value; });
  out["lower_guard_at"] = at(lower_guard);
  out["guaranteed_region"] = PyRegion{gr.region, g.r()};
  out["outer_area"] = gr.outer_area;
  py::dict wc;
  wc["k"] = worst.at.k;
  wc["q"] = problem.uses_q() ? py::object(py::float_(worst.at.q)) : py::object(py::none());
  wc["mu"] = worst.at.mu;
  wc["area"] = worst.area;
  out["worst_case"] = wc;
  py::list notes;
  for (const auto& note : study.notes) notes.append(note);
  out["notes"] = notes;
  py::dict solvers;  // per sweep that answered, as the command's JSON "solvers"
  for (const auto& r : study.runs) {
    py::dict d;
    d["iterations"] = r.envelope.stats.iterations;
    d["evaluations"] = r.envelope.stats.evaluations;
    d["local_solves"] = r.envelope.stats.local_solves;
    d["seconds"] = r.envelope.stats.seconds;
    solvers[py::str(std::string(solver_name(r.solver)))] = d;
  }
  out["solvers"] = solvers;
  return out;
}

// The check of the paper as the CLI's `verify --json` writes it (the same
// function, verify::to_json); __init__.py turns the text into Python objects.
std::string verify_json(const std::string& derivations, const py::int_& samples_arg,
                        const py::int_& threads_arg) {
  const long samples = count_of<long>(samples_arg, "samples");
  const int threads = count_of<int>(threads_arg, "threads");
  if (samples < 1) throw InputError(fmt::format("samples must be >= 1 (got {})", samples));
  if (threads < 1) throw InputError(fmt::format("threads must be >= 1 (got {})", threads));
  return interruptible([&] {
    const auto files = verify::load_derivations(derivations);
    verify::CheckReport rep = verify::check(files);
    rep.numeric = verify::cross_check(files, rep, samples, verify::kCrossCheckSeed, threads);
    return verify::to_json(rep).dump(2);
  });
}

// The holes of a call (D for both, or R1 and R2), validated with the pegs
// (parts.hpp), which are validated first; `command` names the call in the
// message for missing holes.
Holes holes_of(const Geometry& g, std::optional<double> D, std::optional<double> R1,
               std::optional<double> R2, const char* command) {
  validate(g);
  if (D && (R1 || R2)) throw InputError("give either D or R1 and R2, not both");
  if ((R1 || R2) && !(R1 && R2)) throw InputError("give both R1 and R2 (or D)");
  if (!D && !R1) throw InputError(fmt::format("{} needs the holes: give D (or R1 and R2)", command));
  const Holes h = D ? Holes{*D / 2, *D / 2} : Holes{*R1, *R2};
  validate(g, h);
  return h;
}

// The depth, tilt and sweep of a states() call, as the command checks them;
// the sweep's sample count.
long check_states_call(std::optional<double> depth, std::optional<double> tilt,
                       std::optional<std::pair<double, double>> depth_range, const py::int_& samples_arg) {
  const long samples = count_of<long>(samples_arg, "samples");
  if (depth && depth_range) throw InputError("give either depth or depth_range, not both");
  if (!depth && !depth_range) throw InputError("give depth or depth_range=(A, B)");
  if (tilt && !depth) throw InputError("tilt needs depth (not depth_range)");
  if (depth && !(*depth > 0)) throw InputError(fmt::format("depth must be > 0 (got {})", *depth));
  if (depth_range) {
    const auto [lo, hi] = *depth_range;
    if (!(lo > 0) || !(hi > 0)) throw InputError("depth_range: both ends must be > 0");
    if (!(hi > lo)) throw InputError(fmt::format("depth_range needs A < B (got ({}, {}))", lo, hi));
    io::require_sweep_samples(samples, "samples");
  }
  if (tilt && !(std::abs(*tilt) < std::numbers::pi / 2))
    throw InputError(fmt::format("tilt must satisfy |THETA| < pi/2 (got {})", *tilt));
  return samples;
}

// `dualpeg states --parts FILE --json` (dualpeg/io/states_run.hpp): any number of pegs.
std::string row_states_json(const std::string& parts_path, std::optional<double> depth,
                            std::optional<double> tilt,
                            std::optional<std::pair<double, double>> depth_range,
                            const py::int_& samples_arg) {
  const long samples = check_states_call(depth, tilt, depth_range, samples_arg);
  const io::PartsFile parts = io::read_parts_file(parts_path);
  return interruptible([&] {
    if (depth) return io::row_states_json(io::row_states_at(parts, *depth, tilt)).dump(2);
    return io::row_sweep_json(parts, depth_range->first, depth_range->second, static_cast<int>(samples));
  });
}

// `dualpeg states --json` (the same functions, dualpeg/io/states_run.hpp): at one depth
// (with a tilt: the fit interval and where the pegs get stuck) or over a
// depth range; the pegs given or the bundled two-point-outer ones.
std::string states_json(const std::optional<Geometry>& geometry, std::optional<double> D,
                        std::optional<double> R1, std::optional<double> R2,
                        std::optional<double> depth, std::optional<double> tilt,
                        std::optional<std::pair<double, double>> depth_range,
                        const py::int_& samples_arg) {
  const long samples = check_states_call(depth, tilt, depth_range, samples_arg);
  const Geometry given = geometry ? *geometry : default_geometry(Mode::TwoPointOuter);
  const Geometry g{given, given.friction, depth ? *depth : depth_range->first};  // the depth stands in for l, as in the CLI
  const Holes h = holes_of(g, D, R1, R2, "states");
  return interruptible([&] {
    if (depth) return io::states_json(io::states_at(g, h, *depth, tilt)).dump(2);
    return io::sweep_json(g, h, depth_range->first, depth_range->second, static_cast<int>(samples));
  });
}

// The pegs, holes and chamfer of insert() and design(), as the CLI's
// --geometry/--D/--chamfer: the given geometry (its l replaced by depth_max) or the
// bundled two-point-inner one, as the CLI's default; the holes are required.
struct ChamferedParts {
  Geometry g;
  Holes holes;
  Chamfer chamfer;
};
ChamferedParts chamfered_parts(const std::optional<Geometry>& geometry, std::optional<double> D,
                               std::optional<double> R1, std::optional<double> R2, double chamfer,
                               double chamfer_angle_deg, double depth_max, const char* command) {
  ChamferedParts out;
  out.g = geometry ? *geometry : default_geometry(Mode::TwoPointInner);
  out.holes = holes_of(out.g, D, R1, R2, command);
  out.chamfer.width = chamfer;
  if (!(chamfer_angle_deg > 0 && chamfer_angle_deg < 90))
    throw InputError(fmt::format("chamfer_angle must be between 0 and 90 degrees (got {})",
                                 chamfer_angle_deg));
  out.chamfer.angle = chamfer_angle_deg * std::numbers::pi / 180;
  if (depth_max > 0) out.g.l = depth_max;  // as the CLI: the end depth stands in for l
  return out;
}

// The quasi-static insertion (insertion.hpp) as `dualpeg insert --json`
// writes it (the same function, io::insertion_json); __init__.py parses the
// text.
// The support and the run's steps, as either problem has them; then the run
// as the command's JSON.
template <class Problem>
std::string run_insert_json(Problem& p, const std::array<double, 3>& compliance, const std::array<double, 2>& error,
                            double depth_max, const py::int_& steps_arg) {
  const long steps = count_of<long>(steps_arg, "steps");
  p.compliance = {compliance[0], compliance[1], compliance[2]};
  p.error = {error[0], error[1]};
  p.depth_max = depth_max;
  if (steps < 1 || steps > 1000000)
    throw InputError(fmt::format("steps must be a whole number between 1 and 1000000 (got {})", steps));
  p.steps = static_cast<int>(steps);
  validate(p);
  return interruptible([&] { return io::insertion_json(p, insert(p)).dump(2); });
}

std::string insert_json(const std::optional<Geometry>& geometry, std::optional<double> D,
                        std::optional<double> R1, std::optional<double> R2,
                        const std::array<double, 3>& compliance, const std::array<double, 2>& error,
                        double depth_max, double chamfer, double chamfer_angle_deg,
                        const py::int_& steps_arg) {
  count_of<long>(steps_arg, "steps");  // a bad count is refused before the parts are read
  InsertionProblem p;
  const ChamferedParts parts = chamfered_parts(geometry, D, R1, R2, chamfer, chamfer_angle_deg, depth_max, "insert");
  p.parts = parts.g;
  p.friction = parts.g.friction;
  p.holes = parts.holes;
  p.chamfer = parts.chamfer;
  return run_insert_json(p, compliance, error, depth_max, steps_arg);
}

// The same for a row (`dualpeg insert --parts FILE --json`): the parts
// file's pegs, holes, chamfers and μ.
std::string row_insert_json(const std::string& parts_path, const std::array<double, 3>& compliance,
                            const std::array<double, 2>& error, double depth_max, const py::int_& steps_arg) {
  count_of<long>(steps_arg, "steps");
  RowInsertionProblem p;
  const io::PartsFile parts = io::read_parts_file(parts_path);
  p.row = parts.row;
  p.friction = parts.friction;
  return run_insert_json(p, compliance, error, depth_max, steps_arg);
}

// The compliance box from Python's dict {"kx": (lo, hi), "ktheta": ..., "lc": ...}:
// exactly design.hpp's axes.
ComplianceBounds bounds_of(const std::map<std::string, std::array<double, 2>>& given) {
  ComplianceBounds b;
  for (const auto& [key, range] : given)
    if (!find_word(kComplianceAxes, key))
      throw InputError(fmt::format("bounds has no key '{}' (its keys are {})", echo(key),
                                   word_list(kComplianceAxes, " and ")));
  for (const auto& [axis, key] : kComplianceAxes) {
    const auto it = given.find(std::string(key));
    if (it == given.end())
      throw InputError(fmt::format("bounds needs the keys {} (got no '{}')", word_list(kComplianceAxes, " and "), key));
    b[axis] = {it->second[0], it->second[1]};
  }
  return b;
}

// The compliance design (design.hpp: design_study) as `dualpeg design --json`
// writes it (the same functions, io::design_json); __init__.py parses the text.
std::string design_json(const std::optional<Geometry>& geometry, std::optional<double> D,
                        std::optional<double> R1, std::optional<double> R2,
                        const std::array<std::array<double, 2>, 2>& error_box,
                        const std::array<double, 2>& mu_range,
                        const std::map<std::string, std::array<double, 2>>& bounds, double depth_max,
                        double chamfer, double chamfer_angle_deg, const py::int_& steps,
                        const py::int_& box_points, const py::int_& mu_points, const std::string& objective,
                        const std::string& solver, const py::int_& reference_points,
                        const py::int_& global_evaluations, const py::int_& local_evaluations,
                        const py::int_& max_iterations, const std::optional<std::string>& parts_path) {
  DesignProblem d;
  Geometry given;  // echoed as the input (design_json.hpp)
  if (parts_path) {  // `dualpeg design --parts FILE`: a row, the file's chamfers
    const io::PartsFile row = io::read_parts_file(*parts_path);
    d.row = row.row;
    given.friction = row.friction;
  } else {
    const ChamferedParts parts = chamfered_parts(geometry, D, R1, R2, chamfer, chamfer_angle_deg, depth_max, "design");
    given = parts.g;
    d.parts = parts.g;
    d.holes = parts.holes;
    d.chamfer = parts.chamfer;
  }
  d.errors = {{error_box[0][0], error_box[0][1]}, {error_box[1][0], error_box[1][1]}};
  d.mu = {mu_range[0], mu_range[1]};
  d.bounds = bounds_of(bounds);
  d.depth_max = depth_max;
  d.steps = count_of<int>(steps, "steps");
  d.box_points = count_of<int>(box_points, "box_points");
  d.mu_points = count_of<int>(mu_points, "mu_points");
  d.objective = parse_objective(objective);
  const DesignSolvers solvers = parse_design_solvers(solver, "solver");
  DesignOptions o;
  o.global_evaluations = count_of<int>(global_evaluations, "global_evaluations");
  o.local_evaluations = count_of<int>(local_evaluations, "local_evaluations");
  o.ipopt_iterations = count_of<int>(max_iterations, "max_iterations");
  const int grid = count_of<int>(reference_points, "reference_points");
  validate(d);
  return interruptible([&] { return io::design_json(given, d, design_study(d, solvers, o, grid)).dump(2); });
}

// The pose as the CLI's --sensor-offset D | --sensor-origin X,Y,Z (not both).
SensorModel sensor_model(const std::string& x_axis, const std::string& z_axis, double rotation_deg,
                         std::optional<double> offset,
                         const std::optional<std::array<double, 3>>& origin, const std::string& reports,
                         double mass, const std::array<double, 3>& center_of_mass,
                         const std::array<double, 3>& gravity, double torque_scale,
                         const std::optional<std::array<double, 6>>& bias) {
  SensorModel m;
  m.pose.x_axis = parse_sensor_axis(x_axis, "x_axis");
  m.pose.z_axis = parse_sensor_axis(z_axis, "z_axis");
  m.pose.rotation = rotation_deg * std::numbers::pi / 180;
  if (offset && origin) throw InputError("give either offset or origin, not both");
  if (offset) m.pose.origin = Eigen::Vector3d(0, 0, -*offset);
  if (origin) m.pose.origin = Eigen::Vector3d((*origin)[0], (*origin)[1], (*origin)[2]);
  m.convention = parse_force_convention(reports, "reports");
  m.gravity.mass = mass;
  m.gravity.center_of_mass = Eigen::Vector3d(center_of_mass[0], center_of_mass[1], center_of_mass[2]);
  m.gravity.direction = Eigen::Vector3d(gravity[0], gravity[1], gravity[2]);
  m.torque_scale = torque_scale;
  if (bias)
    for (int i = 0; i < 6; ++i) m.bias(i) = (*bias)[static_cast<std::size_t>(i)];
  return m;
}

// (N, 6) samples → (N, 3) wrenches at O and (N, 3) dropped parts.
py::dict sensor_to_wrench(const Array& samples, SensorModel m, const py::int_& bias_samples_arg) {
  const long bias_samples = count_of<long>(bias_samples_arg, "bias_samples");
  if (samples.ndim() != 2 || samples.shape(1) != 6)
    throw InputError("samples must be an (N, 6) array of (Fx, Fy, Fz, Tx, Ty, Tz)");
  const py::ssize_t n = samples.shape(0);
  const double* s = samples.data();
  const auto sample = [&](py::ssize_t i) { return Eigen::Map<const SensorSample>(s + 6 * i); };
  if (bias_samples < 0) throw InputError("bias_samples must be >= 0");
  if (bias_samples > 0) {
    if (bias_samples > n)
      throw InputError(fmt::format("bias_samples = {} but there are only {} samples", bias_samples, n));
    BiasEstimator bias;
    for (py::ssize_t i = 0; i < bias_samples; ++i) bias.add(sample(i));
    m.bias = bias.mean();
  }
  const SensorTransform to_o(m);
  Array wrench({n, py::ssize_t{3}}), dropped({n, py::ssize_t{3}});
  double *pw = wrench.mutable_data(), *pd = dropped.mutable_data();
  {
    // The loop touches only these buffers: other Python threads run meanwhile.
    const py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const PlanarWrench p = [&] {
        try {
          return to_o(sample(i));
        } catch (const InputError& e) {
          throw InputError(fmt::format("samples row {}: {}", i, e.what()));
        }
      }();
      for (int c = 0; c < 3; ++c) {
        pw[3 * i + c] = p.wrench(c);
        pd[3 * i + c] = p.dropped(c);
      }
    }
  }
  py::dict out;
  out["wrench"] = wrench;
  out["dropped"] = dropped;
  out["bias"] = py::make_tuple(m.bias(0), m.bias(1), m.bias(2), m.bias(3), m.bias(4), m.bias(5));
  return out;
}

// tolerance() in this process, through the io layer as `dualpeg tolerance`
// (dualpeg/io/tolerance_run.hpp): the study read by the capped reader, the
// report and the partials byte for byte what `--json -` writes. samples, seed
// and threads arrive as the decimal text of Python ints (tolerance.py) and are
// read by the command's grammar and ranges (parse.hpp: parse_whole), in the
// command's order, so a refusal is the command's message with the keyword
// for the flag.
struct StudyRun {
  Study study;
  std::uint64_t samples = 0, seed = 0;
};

// samples and seed as given (before the study is read: the command's order),
// and the text's size checked.
struct RunCounts {
  std::optional<std::uint64_t> samples, seed;
};
RunCounts run_counts(const std::string& text, const std::string& source, const std::optional<std::string>& samples,
                     const std::optional<std::string>& seed) {
  RunCounts c;
  if (samples) c.samples = parse_whole(*samples, "samples", 1, kMaxSamples);
  if (seed) c.seed = parse_whole(*seed, "seed", 0, std::numeric_limits<std::uint64_t>::max());
  if (text.size() > io::kMaxInputFileBytes)  // a shard's text (a file's was capped when read)
    throw InputError(io::too_large(echo(source, 200), io::kMaxInputFileBytes));
  return c;
}

// A study of two pegs (shards and a client's run: parse_study_toml refuses a
// row study, saying that it runs whole).
StudyRun study_run(const std::string& text, const std::string& source,
                   const std::optional<std::string>& samples, const std::optional<std::string>& seed) {
  const RunCounts c = run_counts(text, source, samples, seed);
  StudyRun r{io::parse_study_toml(text, source)};
  r.samples = c.samples.value_or(r.study.samples);
  r.seed = c.seed.value_or(r.study.seed);
  return r;
}

std::string report_text_json(const Study& st, std::uint64_t samples, std::uint64_t seed, const Tally& t) {
  return io::report_json(st, samples, seed, t, summarise(st, t)).dump(2) + "\n";
}

// A whole run: `dualpeg tolerance STUDY --json - --threads T [--samples N] [--seed S]`.
std::string tolerance_json(const std::string& path, const std::optional<std::string>& samples,
                           const std::optional<std::string>& seed, const std::string& threads_text) {
  const auto threads = static_cast<int>(parse_whole(threads_text, "threads", 1, io::kMaxThreads));
  const std::string text = io::read_file(path);
  const RunCounts c = run_counts(text, path, samples, seed);
  const io::AnyStudy any = io::parse_any_study_toml(text, path);
  if (const auto* row = std::get_if<RowStudy>(&any)) {  // a row of pegs (tolerance_rows.hpp)
    const std::uint64_t n = c.samples.value_or(row->samples), s = c.seed.value_or(row->seed);
    const RowTally t = interruptible([&] { return io::run_cancellable(*row, s, {0, n}, threads); });
    return io::row_report_json(*row, n, s, t, summarise(*row, t)).dump(2) + "\n";
  }
  const StudyRun r{std::get<Study>(any), c.samples.value_or(std::get<Study>(any).samples),
                   c.seed.value_or(std::get<Study>(any).seed)};
  const Tally t = interruptible([&] { return io::run_cancellable(r.study, r.seed, {0, r.samples}, threads); });
  return report_text_json(r.study, r.samples, r.seed, t);
}

// Shard index of count (a Dask task): `dualpeg tolerance --shard I/N --json -`.
std::string tolerance_shard(const std::string& text, const std::string& index_text,
                            const std::string& count_text, const std::optional<std::string>& samples,
                            const std::optional<std::string>& seed) {
  const StudyRun r = study_run(text, "study_text", samples, seed);
  const std::uint64_t count = parse_whole(count_text, "count", 1, io::kMaxShards);
  const std::uint64_t index = parse_whole(index_text, "index", 0, count - 1);
  const IndexRange range = shard_range(r.samples, index, count);
  const Tally t = interruptible([&] { return io::run_cancellable(r.study, r.seed, range, 1); });
  return io::partial_json({"study_text", text, r.study, r.samples, r.seed, count, {index}, t}).dump() + "\n";
}

// The shards' partials (texts) added up: `dualpeg tolerance merge PARTS --json -`.
std::string tolerance_merge(const std::vector<std::string>& parts) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < parts.size(); ++k) names.push_back(fmt::format("part {}", k));
  const io::Partial run = io::merge_partials(names, [&parts](std::size_t k) { return parts[k]; });
  return report_text_json(run.study, run.samples, run.seed, run.tally);
}

}  // namespace

PYBIND11_MODULE(_dualpeg, mod) {
  mod.doc() = "dualpeg: jamming diagrams of dual peg-in-hole insertion (C++ core)";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, spelled(e, kKeywordSpelling).c_str());
    } catch (const SolverError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::list modes, line_columns, statuses;
  for (Mode m : kAllModes) modes.append(std::string(mode_name(m)));
  for (const char* c : kLineColumns) line_columns.append(c);
  for (Status s : {Status::Slide, Status::Jam, Status::Boundary, Status::NoInsertionForce})
    statuses.append(std::string(status_name(s)));
  mod.attr("MODES") = py::tuple(modes);
  mod.attr("LINE_COLUMNS") = py::tuple(line_columns);
  mod.attr("STATUS_NAMES") = py::tuple(statuses);  // index = the status code of classify()

  py::class_<Geometry>(mod, "Geometry", R"doc(Peg and hole dimensions (geometry.hpp), and the friction and depth.

Lengths in one unit (mm in the bundled files).

Parameters
----------
mu : float
    Coulomb friction coefficient (> 0).
l : float
    Insertion depth (> 0).
sp, sh : float
    Centre distances of the pegs and of the holes.
d : float, optional
    Diameter of both pegs; or give ``r1`` and ``r2``.
r1, r2 : float, optional
    Radii of the left and right peg.

Raises
------
ValueError
    A value outside the model's domain, naming the field.

Examples
--------
>>> import dualpeg
>>> g = dualpeg.Geometry(mu=0.2, l=5, sp=30, sh=30.02, d=10)
>>> g
Geometry(mu=0.2, l=5, r1=5, r2=5, sp=30, sh=30.02)
>>> round(g.lambda_, 6)
2.5
)doc")
      .def(py::init(&make_geometry), py::kw_only(), py::arg("mu"), py::arg("l"), py::arg("sp"),
           py::arg("sh"), py::arg("d") = py::none(), py::arg("r1") = py::none(),
           py::arg("r2") = py::none())
      .def_static("default", [](const std::string& mode) { return default_geometry(parse_mode(mode)); },
                  py::arg("mode"), R"doc(The bundled default geometry of a mode.

Parameters
----------
mode : str
    A mode name (``dualpeg.MODES``).

Returns
-------
Geometry

Raises
------
ValueError
    An unknown mode.

Examples
--------
>>> import dualpeg
>>> dualpeg.Geometry.default("four-point")
Geometry(mu=0.2, l=5, r1=5, r2=4, sp=30, sh=30)
)doc")
      .def_static("from_file", [](const std::filesystem::path& path) { return io::read_geometry_file(path.string()); },
                  py::arg("path"), R"doc(A geometry file, read as ``--geometry FILE`` is (dualpeg/io/geometry_file.hpp).

Parameters
----------
path : str or os.PathLike
    A TOML file with ``mu``, ``l``, ``sp``, ``sh`` and ``d`` or ``r1``, ``r2``.

Returns
-------
Geometry

Raises
------
ValueError
    An unreadable file, a missing or bad key (named), a value outside the domain.

Examples
--------
>>> import dualpeg
>>> dualpeg.Geometry.from_file("geometries/inner.toml")
Geometry(mu=0.2, l=5, r1=5, r2=5, sp=30, sh=30.02)
)doc")
      .def_property_readonly("mu", [](const Geometry& g) { return g.friction.mu; })
      .def_readonly("l", &Geometry::l)
      .def_readonly("r1", &Geometry::r1)
      .def_readonly("r2", &Geometry::r2)
      .def_readonly("sp", &Geometry::sp)
      .def_readonly("sh", &Geometry::sh)
      .def_property_readonly("r", &Geometry::r, "(r1 + r2)/2, the moment normaliser")
      .def_property_readonly("lambda_", &Geometry::lambda, "l/(2 r mu)")
      .def("__repr__", [](const Geometry& g) {
        return fmt::format("Geometry(mu={:g}, l={:g}, r1={:g}, r2={:g}, sp={:g}, sh={:g})", g.friction.mu, g.l,
                           g.r1, g.r2, g.sp, g.sh);
      });

  py::class_<PyRegion>(mod, "Region", R"doc(A slide region of the jamming diagram (diagram.hpp), with its moment normaliser r.

A wrench (X, Y) = (Fx/Fz, M/(r Fz)) inside the region slides; outside, it jams.
Attributes: ``vertices`` (n, 2), ``half_planes`` (n, 3) rows (a_X, a_Y, b) with
a·(X, Y) <= b, ``area``, ``bounded``, ``empty``, ``r``.

Examples
--------
>>> import dualpeg
>>> reg = dualpeg.diagram("two-point-inner").region
>>> reg.bounded, reg.vertices.shape[1]
(True, 2)
)doc")
      .def_property_readonly("vertices", [](const PyRegion& r) { return vertices_array(r.region); },
                             "(n, 2) counter-clockwise vertices in (X, Y); empty when empty")
      .def_property_readonly("half_planes", [](const PyRegion& r) { return half_planes_array(r.region); },
                             "(n, 3) rows (a_X, a_Y, b): the region is a·(X, Y) <= b")
      .def_property_readonly("area", [](const PyRegion& r) { return r.region.area; })
      .def_property_readonly("bounded", [](const PyRegion& r) { return r.region.bounded; })
      .def_property_readonly("empty", [](const PyRegion& r) { return r.region.empty(); })
      .def_readonly("r", &PyRegion::r);

  py::class_<PyDiagram>(mod, "Diagram", R"doc(The jamming diagram of one mode (what :func:`diagram` returns).

Attributes: ``mode``, ``geometry``, ``k``, ``q``, ``lines`` (2, 7): the sliding
lines of tilt + and tilt −, columns ``dualpeg.LINE_COLUMNS``; ``region``
(:class:`Region`). From parts (``diagram(parts=..., depth=...)``) also
``state`` and ``sites`` (each tilt's line's sites); ``geometry`` is None there,
and ``mode`` None unless the state is a paper mode.

Examples
--------
>>> import dualpeg
>>> d = dualpeg.diagram("two-point-inner")
>>> d.mode, d.lines.shape
('two-point-inner', (2, 7))
)doc")
      .def_property_readonly("mode",
                             [](const PyDiagram& d) {
                               return d.mode ? std::optional<std::string>(mode_name(*d.mode)) : std::nullopt;
                             },
                             "the paper's mode; None for a row's state that is not one")
      .def_readonly("geometry", &PyDiagram::geometry, "the geometry; None for parts")
      .def_readonly("state", &PyDiagram::state, "parts: the state reached (as the CLI's 'state'); else None")
      .def_readonly("sites", &PyDiagram::sites, "parts: the sites of tilt +'s and tilt -'s lines; else None")
      .def_property_readonly("k", [](const PyDiagram& d) { return d.ratios.k; })
      .def_property_readonly("q", [](const PyDiagram& d) { return d.ratios.q; })
      .def_property_readonly("lines", [](const PyDiagram& d) { return lines_array(d.lines); },
                             "(2, 7) rows tilt +, tilt -; columns LINE_COLUMNS")
      .def_readonly("region", &PyDiagram::region);

  mod.def("diagram", &diagram, py::arg("mode"), py::arg("geometry") = py::none(), py::kw_only(),
          py::arg("k") = py::none(), py::arg("q") = py::none(), py::arg("any_spacing") = false,
          R"doc(The jamming diagram of a mode, as ``dualpeg diagram --mode MODE``.

Parameters
----------
mode : str
    A mode name (``dualpeg.MODES``).
geometry : Geometry, optional
    Default: the mode's bundled geometry.
k, q : float, optional
    The force ratios (>= 0, ``math.inf`` allowed; default 1), only for the
    modes that have them.
any_spacing : bool, optional
    Skip the mode's spacing condition (Sp against Sh).

Returns
-------
Diagram

Raises
------
ValueError
    An unknown mode, a ratio the mode does not have or out of range, a
    geometry that breaks the mode's condition.

Examples
--------
>>> import dualpeg
>>> d = dualpeg.diagram("three-point-outer", k=2)
>>> d.k
2.0
)doc");
  mod.def("_row_diagram", &row_diagram, py::arg("parts"), py::arg("depth"), py::arg("mode"), py::arg("k"),
          py::arg("q"), py::arg("tilt_sign"));
  mod.def("_classify_many", &classify_many, py::arg("region"), py::arg("wrenches"),
          py::arg("tol") = 1e-9, py::arg("out") = py::none());
  mod.def("_classify_one", &classify_one, py::arg("region"), py::arg("wrench"), py::arg("tol") = 1e-9);
  mod.def("_envelope", &envelope, py::arg("mode"), py::arg("geometry"), py::arg("k_range"),
          py::arg("q_range"), py::arg("mu_range"), py::arg("samples"), py::arg("solver"),
          py::arg("nlopt_global"), py::arg("max_iterations"), py::arg("any_spacing"));
  mod.def("_verify_json", &verify_json, py::arg("derivations"), py::arg("samples"),
          py::arg("threads"));

  // Two pegs of a parts file as the paper's geometry at a depth (row.hpp:
  // pair_geometry), for envelope(parts=, depth=) as `envelope --parts F --depth L`.
  mod.def("_pair_geometry", [](const std::string& parts_path, double depth) {
    const io::PartsFile parts = io::read_parts_file(parts_path);
    return pair_geometry(parts.row, parts.friction, depth);
  });
  mod.def("_insert_json", &insert_json);
  mod.def("_row_insert_json", &row_insert_json);
  mod.def("_design_json", &design_json);
  mod.def("_states_json", &states_json);
  mod.def("_row_states_json", &row_states_json);
  // `dualpeg wedge --parts FILE --depth L --json` (dualpeg/io/wedge_run.hpp).
  mod.def("_row_wedge_json", [](const std::string& parts_path, double depth) {
    if (!(depth > 0)) throw InputError(fmt::format("depth must be > 0 (got {})", depth));
    const io::PartsFile parts = io::read_parts_file(parts_path);
    return io::row_wedge_json(parts, states_at_depth(parts.row, parts.friction, depth)).dump(2);
  });
  // `dualpeg wedge --contacts FILE --json` (the same functions, dualpeg/io/wedge_run.hpp):
  // the geometry given or the bundled one-point geometry, as the CLI's default.
  mod.def("_wedge_json", [](const std::string& contacts, const std::optional<Geometry>& geometry) {
    const Geometry g = geometry ? *geometry : default_geometry(Mode::OnePoint);
    validate(g);
    return io::wedge_json(io::wedge_run(contacts, g)).dump(2);
  });

  py::class_<SensorModel>(mod, "SensorModel", "How a 6-axis sensor sits on the tool (sensor.hpp)");
  mod.def("_sensor_model", &sensor_model);
  mod.def("torque_scale",
          [](const std::string& t, const std::string& l) { return torque_scale(t, l, "torque_unit", "length_unit"); },
          py::arg("torque_unit") = "N*m", py::arg("length_unit") = "mm",
          R"doc(The factor from a torque unit to N·(length unit).

Parameters
----------
torque_unit : str
    ``"N*m"`` or ``"N*mm"``.
length_unit : str
    ``"mm"`` or ``"m"``.

Returns
-------
float

Raises
------
ValueError
    An unknown unit, naming the keyword.

Examples
--------
>>> import dualpeg
>>> dualpeg.torque_scale("N*m", "mm")
1000.0
)doc");
  mod.def("_sensor_to_wrench", &sensor_to_wrench);
  mod.def("_real_array", &real_array, py::arg("array"), py::arg("what"));
  // A study file's text by the command's own capped reader (dualpeg/io/files.hpp).
  mod.def("_read_input_file", [](const std::string& path) { return io::read_file(path); });
  mod.def("_tolerance_json", &tolerance_json);
  mod.def("_tolerance_shard", &tolerance_shard);
  mod.def("_tolerance_merge", &tolerance_merge);
  // The checks of a run (tolerance_json's) on the client before a cluster run:
  // its errors name the study file, as a local run's do.
  mod.def("_tolerance_check", [](const std::string& text, const std::string& path,
                                 const std::optional<std::string>& samples,
                                 const std::optional<std::string>& seed) { study_run(text, path, samples, seed); });
}
