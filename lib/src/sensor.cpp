#include "dualpeg/sensor.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <string>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/vocabulary.hpp"

namespace dualpeg {
namespace {

struct AxisFacts {
  SensorAxis axis;
  std::string_view name;
  Eigen::Vector3d unit;  // in the sensor frame
};
// The one table of sensor axes: name and unit vector.
const std::array<AxisFacts, 6> kAxes = {{
    {SensorAxis::PlusX, "+x", {1, 0, 0}},
    {SensorAxis::MinusX, "-x", {-1, 0, 0}},
    {SensorAxis::PlusY, "+y", {0, 1, 0}},
    {SensorAxis::MinusY, "-y", {0, -1, 0}},
    {SensorAxis::PlusZ, "+z", {0, 0, 1}},
    {SensorAxis::MinusZ, "-z", {0, 0, -1}},
}};

constexpr Vocabulary<ForceConvention, 2> kConventions = {
    {{ForceConvention::OnTool, "on-tool"}, {ForceConvention::ByTool, "by-tool"}}};
static_assert(in_enum_order(kConventions));

const AxisFacts& facts(SensorAxis a) { return kAxes[static_cast<std::size_t>(a)]; }

void require_finite(const Eigen::Ref<const Eigen::VectorXd>& v, std::string_view what) {
  if (!v.allFinite()) throw InputError(fmt::format("{} must be finite", what));
}

}  // namespace

SensorAxis parse_sensor_axis(std::string_view text, std::string_view what) {
  std::string t(text);
  if (t.size() == 1) t = "+" + t;
  for (auto& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& f : kAxes)
    if (f.name == t) return f.axis;
  throw InputError(fmt::format("{} must be a sensor axis +x, -x, +y, -y, +z or -z (got '{}')",
                               what, echo(text)));
}

std::string_view sensor_axis_name(SensorAxis a) { return facts(a).name; }

ForceConvention parse_force_convention(std::string_view text, std::string_view what) {
  if (const auto c = find_word(kConventions, text)) return *c;
  throw InputError(fmt::format("{} must be {} (got '{}')", what, word_list(kConventions), echo(text)));
}

double torque_scale(std::string_view torque_unit, std::string_view length_unit, std::string_view torque_what,
                    std::string_view length_what) {
  double torque_in_nm = 0, length_in_m = 0;
  if (torque_unit == "N*m") torque_in_nm = 1;
  else if (torque_unit == "N*mm") torque_in_nm = 1e-3;
  else throw InputError(fmt::format("{} must be N*m or N*mm (got '{}')", torque_what, echo(torque_unit)));
  if (length_unit == "m") length_in_m = 1;
  else if (length_unit == "mm") length_in_m = 1e-3;
  else throw InputError(fmt::format("{} must be mm or m (got '{}')", length_what, echo(length_unit)));
  return torque_in_nm / length_in_m;
}

void validate(const SensorModel& m) {
  const auto& p = m.pose;
  if ((facts(p.x_axis).unit.cwiseAbs() - facts(p.z_axis).unit.cwiseAbs()).isZero())
    throw InputError(fmt::format("sensor x axis ({}) and z axis ({}) must be different sensor axes",
                                 sensor_axis_name(p.x_axis), sensor_axis_name(p.z_axis)));
  if (!std::isfinite(p.rotation)) throw InputError("sensor rotation must be finite");
  require_finite(p.origin, "sensor origin");
  if (!(m.torque_scale > 0) || !std::isfinite(m.torque_scale))
    throw InputError(fmt::format("sensor torque scale must be finite and > 0 (got {})", m.torque_scale));
  require_finite(m.bias, "sensor bias");
  const auto& g = m.gravity;
  if (!(g.mass >= 0) || !std::isfinite(g.mass))
    throw InputError(fmt::format("tool mass must be finite and >= 0 (got {})", g.mass));
  if (!(g.g > 0) || !std::isfinite(g.g))
    throw InputError(fmt::format("gravity g must be finite and > 0 (got {})", g.g));
  require_finite(g.center_of_mass, "tool centre of mass");
  require_finite(g.direction, "gravity direction");
  if (g.mass > 0 && g.direction.norm() == 0)
    throw InputError("gravity direction must not be zero when a tool mass is given");
  if (const std::string why = tool_weight_problem(g); !why.empty())
    throw InputError(fmt::format("tool mass {}: {}", g.mass, why));
}

std::string tool_weight_problem(const ToolGravity& g) {
  const double weight = g.mass * g.g;
  if (!std::isfinite(weight))
    return fmt::format("its weight m*g = {:.6g} N must be finite (below 1.8e308 N)", weight);
  const double moment = weight * g.center_of_mass.norm();
  if (!std::isfinite(moment))
    return fmt::format("the weight's moment about O, |centre of mass|*m*g = {:.6g}, must be finite (below 1.8e308)",
                       moment);
  return "";
}

Eigen::Matrix3d sensor_rotation(const SensorPose& pose) {
  // R maps the named sensor axes a (→ u, the diagram's x turned by φ about z)
  // and b (→ ẑ); both triads are right-handed, so R = [u, ẑ, u×ẑ]·[a, b, a×b]ᵀ.
  const Eigen::Vector3d a = facts(pose.x_axis).unit, b = facts(pose.z_axis).unit;
  const Eigen::Vector3d u(std::cos(pose.rotation), std::sin(pose.rotation), 0), z = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d in_s, in_p;
  in_s << a, b, a.cross(b);
  in_p << u, z, u.cross(z);
  return in_p * in_s.transpose();
}

SensorTransform::SensorTransform(const SensorModel& m) : model_(m) {
  validate(m);
  r_ps_ = sensor_rotation(m.pose);
  const auto& g = m.gravity;
  weight_force_ = g.mass > 0 ? Eigen::Vector3d(g.mass * g.g * g.direction.normalized())
                             : Eigen::Vector3d::Zero();
  weight_moment_ = g.center_of_mass.cross(weight_force_);
}

PlanarWrench SensorTransform::operator()(const SensorSample& s) const {
  if (!s.allFinite())
    throw InputError(fmt::format("sensor sample ({}, {}, {}, {}, {}, {}) must be finite", s(0),
                                 s(1), s(2), s(3), s(4), s(5)));
  const SensorSample d = s - model_.bias;
  const double sign = model_.convention == ForceConvention::OnTool ? 1.0 : -1.0;
  const Eigen::Vector3d f_sensor = r_ps_ * (sign * d.head<3>());  // through S, in P
  const Eigen::Vector3d t_sensor = r_ps_ * (sign * model_.torque_scale * d.tail<3>());
  const Eigen::Vector3d f = f_sensor + weight_force_;
  // Moved to O: T_O = T_S + p_OS × F_S (the sensor's force acts through S).
  const Eigen::Vector3d t = t_sensor + model_.pose.origin.cross(f_sensor) + weight_moment_;
  return {{f.x(), f.z(), t.y()}, {f.y(), t.x(), t.z()}};
}

SensorSample BiasEstimator::mean() const {
  if (count_ == 0) throw InputError("no samples for the bias (the log has fewer rows than asked)");
  return sum_ / static_cast<double>(count_);
}

}  // namespace dualpeg
