// A tolerance study's inputs and their checks (tolerance.hpp: validate).
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "dualpeg/chamfer.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/tolerance.hpp"

namespace dualpeg {
namespace {

// Tilts beyond this are not a peg-in-hole problem (states.cpp stops there too).
constexpr double kTiltLimit = 1.4;

InputError input_error(Input i, const std::string& what) {
  return InputError(fmt::format("{}: {}", input_key(i), what));
}

// The largest |θ0| the tilt law can draw.
double largest_tilt(const Study& st) {
  const Distribution& theta = st.input(Input::Theta0);
  return std::max(std::abs(theta.low()), std::abs(theta.high()));
}

// The [compliance] table (tolerance.hpp: validate), each message naming its key.
void validate_compliance(const Study& st) {
  const StudyCompliance& c = *st.compliance;
  const auto field = [](std::string_view key, const std::string& what) {
    return InputError(fmt::format("compliance.{}: {}", key, what));
  };
  const auto positive = [&](std::string_view key, double v) {
    if (!(std::isfinite(v) && v > 0))
      throw field(key, fmt::format("must be a finite number > 0 (got {})", v));
  };
  positive("kx", c.kx);
  positive("ktheta", c.ktheta);
  if (!(std::isfinite(c.lc) && c.lc >= 0))
    throw field("lc", fmt::format("must be a finite number >= 0 (got {})", c.lc));
  if (!(std::isfinite(c.chamfer_width) && c.chamfer_width >= 0))
    throw field("chamfer", fmt::format("the width must be a finite number >= 0 (got {})",
                                       c.chamfer_width));
  if (!(c.chamfer_angle > 0 && c.chamfer_angle < std::numbers::pi / 2))
    throw field("chamfer_angle", fmt::format("must be between 0 and 90 degrees (got {} deg)",
                                             c.chamfer_angle * 180 / std::numbers::pi));
  // chamfer.hpp's room for the two inner chamfers, for every part the laws can draw.
  require_wall_between_holes(c.chamfer_width, st.input(Input::Sh).low(),
                             st.input(Input::R1Hole).high(), st.input(Input::R2Hole).high(),
                             "compliance.chamfer", " (at the laws' ends)");
  if (c.steps < 1 || c.steps > 100000)
    throw field("steps", fmt::format("must be in [1, 100000] (got {})", c.steps));
  positive("force_max", c.force_max);
  if (c.force_bins < 1 || c.force_bins > 10000)
    throw field("force_bins", fmt::format("must be in [1, 10000] (got {})", c.force_bins));
  // A law that reaches the insertion model's tilt limit is a study the model
  // cannot run, not an outcome.
  const double theta_max = largest_tilt(st);
  if (!(theta_max < kInsertionTiltLimit))
    throw InputError(fmt::format("{}: the tilt can reach {} rad; the insertion model needs "
                                 "|theta0| < {} rad",
                                 input_key(Input::Theta0), theta_max, kInsertionTiltLimit));
}

// Every law valid, and the inputs that must be positive positive at their laws' low ends.
void validate_laws(const Study& st) {
  for (int k = 0; k < kInputs; ++k) {
    const auto i = static_cast<Input>(k);
    try {
      st.input(i).validate();
    } catch (const InputError& e) {
      throw input_error(i, e.what());
    }
  }
  const auto positive = [&](Input i, const char* what) {
    const double low = st.input(i).low();
    if (!(low > 0))
      throw input_error(
          i, fmt::format("{} must be > 0, but the law can draw {} (truncate it, lo > 0)", what, low));
  };
  positive(Input::Depth, "the target depth");
  positive(Input::Mu, "friction");
  for (Input i : {Input::R1Peg, Input::R2Peg, Input::R1Hole, Input::R2Hole, Input::Sp, Input::Sh})
    positive(i, "a length");
  const double theta_max = largest_tilt(st);
  if (!(theta_max < kTiltLimit))
    throw input_error(Input::Theta0, fmt::format("the tilt can reach {} rad; it must stay below {} rad",
                                                 theta_max, kTiltLimit));
}

// Parts with no spread that cannot be inserted at all are refused, not counted.
void validate_fixed_parts(const Study& st) {
  const bool fixed_parts = std::none_of(st.inputs.begin(), st.inputs.begin() + index(Input::Mu),
                                        [](const Distribution& d) { return d.spread(); });
  if (!fixed_parts) return;
  // The fixed values; μ and the depth at their laws' low ends (μ kept > 0).
  SampleInputs at;
  for (std::size_t k = 0; k < at.value.size(); ++k) at.value[k] = st.inputs[k].low();
  at.value[static_cast<std::size_t>(index(Input::Mu))] = std::max(at[Input::Mu], 1e-300);
  try {
    validate(sample_geometry(at), sample_holes(at));
  } catch (const InputError& e) {
    throw InputError(fmt::format("the fixed parts cannot be inserted at all: {}", e.what()));
  }
}

}  // namespace

std::string_view input_key(Input i) {
  static constexpr std::array<std::string_view, kInputs> keys = {
      "sp", "sh", "r1", "r2", "R1", "R2", "mu", "eps0", "theta0", "depth", "X", "Y"};
  return keys[static_cast<std::size_t>(index(i))];
}
std::string_view input_title(Input i) {
  static constexpr std::array<std::string_view, kInputs> titles = {
      "peg pitch Sp",         "hole pitch Sh",          "left peg radius r1",
      "right peg radius r2",  "left hole radius R1",    "right hole radius R2",
      "friction mu",          "lateral error eps0",     "angular error theta0 (rad)",
      "target depth",         "wrench X = Fx/Fz",       "wrench Y = M/(r Fz)"};
  return titles[static_cast<std::size_t>(index(i))];
}

void validate(const Study& st) {
  check_samples(st.samples, "samples:");
  validate_laws(st);
  if (!(std::isfinite(st.capture) && st.capture >= 0))
    throw InputError(fmt::format("capture: must be a finite number >= 0 (got {})", st.capture));
  if (st.depth_bins < 1 || st.depth_bins > 10000)
    throw InputError(fmt::format("depth_bins: must be in [1, 10000] (got {})", st.depth_bins));
  if (st.compliance) validate_compliance(st);
  validate_fixed_parts(st);
}

}  // namespace dualpeg
