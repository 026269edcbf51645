#include "design/design_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "design/design_error.hpp"
#include "design/pole_placement.hpp"
#include "design/polynomial.hpp"

namespace slimo::design {

using plant_models::BlockedDamping;
using plant_models::Load;
using plant_models::LoadCondition;
using plant_models::PlantKind;

namespace {

// Share of the current-limiter input one quantum may move (5.4.6: "de l'ordre de 10 %").
constexpr double kQuantizationShare = 0.1;

// A real part above this is an unstable pole; the blocked load's integrators sit at 0 within
// rounding (1e-13).
constexpr double kUnstableRealPart = 1e-6;  // rad/s

bool has_integrator(const SampledLoop& loop) {
  return !loop.states.empty() && loop.states.back() == "x_R";
}

Eigen::Index plant_order(const SampledLoop& loop) {
  return loop.F.rows() - (has_integrator(loop) ? 1 : 0);
}

// Poles of the sampled loop with a limiter active (4.53a): only the stages below the limiter
// still feed back, and the active segment adds k_mi p_i c_s.
Roots sampled_limitation(const SampledLoop& loop, bool keep_speed_stage, double k_m_p) {
  const Eigen::Index ns = plant_order(loop);
  Eigen::RowVectorXd k = Eigen::RowVectorXd::Zero(ns);
  for (const auto& f : loop.feedback) {
    const Stage stage = stage_of(f);
    if (keep_speed_stage && (stage == Stage::Speed || stage == Stage::Torque)) {
      for (Eigen::Index i = 0; i < ns; ++i) {
        if (loop.states[static_cast<std::size_t>(i)] == f.state) {
          k(i) = loop.k(i);
        }
      }
    }
  }
  k += k_m_p * loop.c.head(ns);
  const Eigen::MatrixXd F = loop.F.topLeftCorner(ns, ns) - loop.h.head(ns) * k;
  return eigenvalues(F);
}

// K_n on a rigid plant (5.73b), K_nM + K_nL on a two-mass plant (6.81): the record holds 0
// for the speed a structure does not feed back.
double speed_limiter_coefficient(const Gains& g) {
  return g.record.K_nM + g.record.K_nL;
}

std::vector<LimitationPoles> sampled_limit_poles(const DesignResult& d, const DesignAnalysis& a,
                                                 bool position_structure) {
  std::vector<LimitationPoles> out;
  const auto z_current = sampled_limitation(d.loop, false, 0.0);
  out.push_back({"current", 0.0, 0.0, z_current, to_continuous(z_current, d.request.T_E)});
  if (!position_structure) {
    return out;
  }
  std::vector<SpeedLimitSegment> segments = a.segments;
  if (segments.empty()) {
    segments.push_back({0.0, 0.0, 0.0});  // a fixed limit
  }
  for (const auto& s : segments) {
    const auto z = sampled_limitation(d.loop, true, a.k_mn * s.p);
    out.push_back({"speed", s.p, s.e_start, z, to_continuous(z, d.request.T_E)});
  }
  return out;
}

// The braking curve of a rigid position structure: its ideal characteristic (5.93) from n_max
// down by halves to the landing speed, with the tangent loop's poles at each point (5.95).
BrakingCurveAnalysis braking_curve_analysis(const DesignResult& d, const Limits& limits,
                                            double k_mn) {
  const auto& p = d.request.plant;
  if (p.kind != PlantKind::Rigid || info(d.request.structure).speed_control) {
    throw DesignError(
        "the braking curve brakes the rigid drive's inertia (5.6.4): use it with the position "
        "structures of a rigid plant; the two-mass axis runs fixed or segments:N");
  }
  if (!(limits.braking_current > 0.0) || limits.braking_current > limits.i_max) {
    throw DesignError(fmt::format("the braking current {} must be in (0, i_max = {}]",
                                  limits.braking_current, limits.i_max));
  }
  BrakingCurveAnalysis b;
  b.braking_current = limits.braking_current;
  b.deceleration = p.phi * b.braking_current / p.T_m;  // (5.85)
  const double T_E = d.request.T_E;
  b.braking_error = ideal_braking_error(limits.n_max, p.T_m, p.T_theta, p.phi, b.braking_current);
  b.landing_speed = b.deceleration * T_E;
  b.landing_error = b.landing_speed * b.landing_speed / (2.0 * p.T_theta * b.deceleration);
  b.stable_down_to = b.braking_error;
  for (double n = limits.n_max; n >= b.landing_speed && b.points.size() < 40; n *= 0.5) {
    BrakingCurvePoint point;
    point.n_lim = n;
    point.e = ideal_braking_error(n, p.T_m, p.T_theta, p.phi, b.braking_current);  // (5.93)
    point.slope = n / (2.0 * point.e);                                             // (5.95b)
    point.z = sampled_limitation(d.loop, true, k_mn * point.slope);
    point.s = to_continuous(point.z, T_E);
    point.stable = std::all_of(point.z.begin(), point.z.end(),
                               [](const std::complex<double>& z) { return std::abs(z) < 1.0; });
    if (point.stable && point.e < b.stable_down_to) {
      b.stable_down_to = point.e;
    }
    b.points.push_back(point);
  }
  return b;
}

// Continuous sliding mode in limitation (2.43a, 2.44): A*_silim = M_silim A_s with
// k_silim = [k_i, coefficients below the limiter] + k_mi p_i c_s.
std::vector<LimitationPoles> continuous_limit_poles(const DesignResult& d, const DesignAnalysis& a,
                                                    bool position_structure) {
  std::vector<LimitationPoles> out;
  if (!d.continuous_gains) {
    return out;
  }
  const auto& r = d.request;
  const DesignModel dm = continuous_design_model(r.structure, r.plant, d.speed_model, r.T_E);
  const Eigen::Index ns = dm.model.order() - (dm.integrator ? 1 : 0);
  const Eigen::MatrixXd A = dm.model.A.topLeftCorner(ns, ns);
  const Eigen::VectorXd b = dm.model.b.head(ns);
  const Eigen::RowVectorXd c = dm.model.c.head(ns);
  const auto limited = [&](bool keep_speed_stage, double k_m_p) {
    Eigen::RowVectorXd k = Eigen::RowVectorXd::Zero(ns);
    k(0) = d.continuous_gains->record.k_i;
    for (const auto& f : dm.feedback) {
      const Stage stage = stage_of(f);
      if (keep_speed_stage && (stage == Stage::Speed || stage == Stage::Torque)) {
        k(dm.model.index_of(f.state)) = d.continuous_gains->of(f);
      }
    }
    k += k_m_p * c;
    return eigenvalues(sliding_mode_matrix(A, b, k));
  };
  const double k_mn = speed_limiter_coefficient(*d.continuous_gains);
  out.push_back({"current", 0.0, 0.0, {}, limited(false, 0.0)});
  if (position_structure) {
    std::vector<SpeedLimitSegment> segments = a.segments;
    if (segments.empty()) {
      segments.push_back({0.0, 0.0, 0.0});
    }
    for (const auto& s : segments) {
      out.push_back({"speed", s.p, s.e_start, {}, limited(true, k_mn * s.p)});
    }
  }
  return out;
}

// The step's time-optimal bound, or a warning saying why the limits cannot make the move.
void time_optimal(const plant_models::PlantParameters& p, const Limits& limits, double step,
                  DesignAnalysis& a) {
  try {
    a.time_optimal_bound = time_optimal_bound(step_bound_request(p, limits, step));
  } catch (const DesignError& e) {
    a.warnings.emplace_back(e.what());
  }
}

}  // namespace

BoundRequest step_bound_request(const plant_models::PlantParameters& p, const Limits& limits,
                                double step) {
  BoundRequest r;
  r.plant = p;
  r.step = step;
  r.i_max = limits.i_max;
  if (limits.speed_limit != SpeedLimitMode::None) {
    r.n_max = limits.n_max;
  }
  r.coulomb = p.defaults.coulomb + (p.kind == PlantKind::TwoMass ? p.defaults.motor_coulomb : 0.0);
  r.viscous = p.defaults.viscous;
  return r;
}

std::vector<QuantizationMaximum> quantization_maxima(const DesignResult& d) {
  const auto& p = d.request.plant;
  std::vector<QuantizationMaximum> out;
  if (p.kind == PlantKind::StateSpace) {
    return out;  // no encoder: its states are not measured in counts
  }
  const double theta_quantum = 1.0 / p.N_cap;                          // (5.16)
  const double speed_quantum = p.T_theta / (p.N_cap * d.request.T_E);  // (3.9), m = 1
  for (const auto& label : firmware::find_structure(d.gains.structure)->gains) {
    QuantizationMaximum q{std::string(label.name), d.gains.record[label.gain], 0.0, ""};
    switch (label.gain) {
      case firmware::Gain::K_nM:
      case firmware::Gain::K_nL:
        q.maximum = kQuantizationShare / speed_quantum;
        q.why = "speed by difference, (3.9)";
        break;
      case firmware::Gain::K_theta:
        q.maximum = kQuantizationShare / theta_quantum;
        q.why = "position, (5.16)";
        break;
      case firmware::Gain::K_mt:
        q.maximum = kQuantizationShare / (2.0 * p.k_t * theta_quantum);
        q.why = "m_t = k_t (theta_M - theta_L), (6.96)";
        break;
      case firmware::Gain::k_i:
      case firmware::Gain::K_R:
      case firmware::Gain::K_w:
        continue;
    }
    out.push_back(std::move(q));
  }
  return out;
}

double quantization_share(const DesignResult& d) {
  double share = 0.0;
  for (const auto& q : quantization_maxima(d)) {
    share = std::max(share, std::abs(q.value) / q.maximum);
  }
  return share;
}

namespace {

void quantization(const DesignResult& d, DesignAnalysis& a) {
  const auto& p = d.request.plant;
  for (const auto& q : quantization_maxima(d)) {
    a.quantization_maxima.emplace_back(q.gain, q.maximum);
    if (std::abs(q.value) > q.maximum) {
      a.warnings.push_back(fmt::format(
          "gain {} = {:.4g} exceeds its quantization maximum {:.4g} ({}: one count moves the "
          "current reference by more than {:.0f} %, 5.4.6)",
          q.gain, q.value, q.maximum, q.why, kQuantizationShare * 100));
    }
  }
  const double theta_quantum = 1.0 / p.N_cap;  // (5.16)
  // (6.102): motor- and load-side quantization errors are independent; x_R sees theta[k-1].
  const firmware::GainRecord<double>& g = d.gains.record;
  const double ratio = p.T_theta / d.request.T_E;
  double sum = std::abs(g.K_R);
  if (p.kind == PlantKind::TwoMass) {
    sum += std::abs(-g.K_mt * p.k_t - g.K_nM * ratio);
    sum += std::abs(g.K_mt * p.k_t - g.K_nL * ratio - g.K_theta);
  } else {
    sum += std::abs(-g.K_nM * ratio - g.K_theta);
  }
  a.command_noise_bound = sum * theta_quantum;
}

// The bridge's largest switching frequency (1.77) beyond what a bridge switches: say so with
// the threshold that would bring it within, f_c,max being inversely proportional to it.
void switching_frequency_warning(const plant_models::PlantParameters& p, DesignAnalysis& a) {
  if (a.f_c_max_hz > kBridgeSwitchingLimitHz) {
    // Rounded up to three digits, so that the threshold it names does bring f_c,max within.
    const double needed = p.delta_sh * a.f_c_max_hz / kBridgeSwitchingLimitHz;
    const double digit = std::pow(10.0, std::floor(std::log10(needed)) - 2.0);
    a.warnings.push_back(fmt::format(
        "the bridge would switch at up to f_c,max = {:.4g} kHz (1.77), beyond {:.0f} kHz: raise "
        "the hysteresis threshold to delta_sh >= {:.3g} (--set delta_sh=...) or the armature "
        "time constant (a series inductor, 5.3)",
        a.f_c_max_hz / 1e3, kBridgeSwitchingLimitHz / 1e3, std::ceil(needed / digit) * digit));
  }
}

void sampling_conditions(const DesignResult& d, DesignAnalysis& a) {
  const double T_E = d.request.T_E;
  for (const auto& pole : d.request.poles) {
    if (pole.imag() == 0.0) {
      const double T = 1.0 / std::abs(pole.real());
      if (T_E > T / 4.0) {
        a.warnings.push_back(
            fmt::format("T_E = {:.4g} s is beyond T_ns/4 = {:.4g} s (3.22) for the pole {}: the "
                        "pseudo-continuous approximations (speed lag, 3.21) lose accuracy",
                        T_E, T / 4.0, format_pole(pole)));
      }
    } else if (pole.imag() > 0.0) {
      const double limit = std::numbers::pi / (4.0 * std::abs(pole));
      if (T_E > limit) {
        a.warnings.push_back(fmt::format(
            "T_E = {:.4g} s is beyond pi/(4 omega_0) = {:.4g} s (3.23) for the poles {}", T_E,
            limit, format_pole(pole)));
      }
    }
  }
  if (a.eigenfrequencies) {
    const double limit = std::numbers::pi / (4.0 * a.eigenfrequencies->omega_0);
    if (T_E > limit) {
      a.warnings.push_back(fmt::format(
          "T_E = {:.4g} s is beyond pi/(4 omega_0) = {:.4g} s (3.23) for the free oscillation "
          "of the axis (omega_0 = {:.4g} rad/s, 6.6)",
          T_E, limit, a.eigenfrequencies->omega_0));
    }
  }
}

// A pole of the blocked-load loop in the right half-plane: while dry friction holds the load
// (6.9), the drive's loop diverges until the load breaks loose (6.10.6, the complete
// structure). Poles at the origin are the blocked position's integrators, not instabilities.
void unstable_blocked_load_warning(DesignAnalysis& a) {
  const auto worst = std::ranges::max_element(
      a.blocked_load_poles, [](const auto& x, const auto& y) { return x.real() < y.real(); });
  if (worst != a.blocked_load_poles.end() && worst->real() > kUnstableRealPart) {
    a.warnings.push_back(fmt::format(
        "with the load blocked by stiction the loop has the unstable pole {} rad/s (6.9, "
        "6.10.6): while dry friction holds the load the drive diverges; a structure without "
        "the transmission torque feedback (two-mass-partial, 6.12) stays stable there",
        format_pole(*worst)));
  }
}

void blocked_load(const DesignResult& d, DesignAnalysis& a) {
  const auto& r = d.request;
  const auto blocked = [&](BlockedDamping damping) {
    const Load load{LoadCondition::Blocked, damping};
    SampledLoop loop = sampled_loop(r.structure, r.plant, d.speed_model, r.T_E, d.gains, load);
    return to_continuous(eigenvalues(loop.closed_loop()), r.T_E);
  };
  a.blocked_load_poles = blocked(BlockedDamping::HoldRelativeDamping);
  a.blocked_load_poles_physical = blocked(BlockedDamping::HoldPhysicalDamping);
  unstable_blocked_load_warning(a);
  if (!d.continuous_gains) {
    return;
  }
  const Load load{LoadCondition::Blocked, BlockedDamping::HoldRelativeDamping};
  const DesignModel dm = continuous_design_model(r.structure, r.plant, d.speed_model, r.T_E, load);
  Eigen::RowVectorXd k = Eigen::RowVectorXd::Zero(dm.model.order());
  k(0) = d.continuous_gains->record.k_i;
  for (const auto& f : dm.feedback) {
    const double sign = f.gain == firmware::Gain::K_R ? -1.0 : 1.0;  // k^T = [k_s^T, -k_R] (1.7)
    k(dm.model.index_of(f.state)) = sign * d.continuous_gains->of(f);
  }
  a.blocked_load_poles_continuous =
      eigenvalues(sliding_mode_matrix(dm.model.A, dm.model.b, k));  // (6.84)
}

}  // namespace

DesignAnalysis analyse(const DesignResult& d, const Limits& limits, std::optional<double> step) {
  const auto& r = d.request;
  const auto& p = r.plant;
  DesignAnalysis a;
  const bool two_mass = p.kind == PlantKind::TwoMass;
  const bool position_structure = !info(r.structure).speed_control;
  if (!(limits.i_max > 0.0) || !std::isfinite(limits.i_max)) {
    throw DesignError(fmt::format("i_max = {} must be finite and > 0", limits.i_max));
  }
  if (p.kind == PlantKind::StateSpace) {  // no current loop, limiters or encoders to analyse
    sampling_conditions(d, a);
    return a;
  }
  if (two_mass) {
    a.eigenfrequencies = plant_models::two_mass_eigenfrequencies(p);
  }
  a.k_mn = speed_limiter_coefficient(d.gains);
  if (position_structure && !limits.segments.empty()) {
    a.segments = limits.segments;
  } else if (position_structure && (limits.speed_limit == SpeedLimitMode::Fixed ||
                                    limits.speed_limit == SpeedLimitMode::Segments)) {
    SegmentRequest s;
    s.i_lim = limits.i_max;
    s.m_r_max = limits.m_r_max;
    s.k_mn = a.k_mn;
    s.n_max = limits.n_max;
    s.count = limits.speed_limit == SpeedLimitMode::Fixed ? 1 : limits.segment_count;
    s.T_m = p.total_mechanical_time_constant();
    s.T_theta = p.T_theta;
    s.phi = p.phi;
    a.segments = speed_limit_segments(s);
  }
  if (position_structure && limits.speed_limit == SpeedLimitMode::BrakingCurve) {
    a.segments = {{0.0, limits.n_max, 0.0}};  // away from braking the limit is n_max
    a.braking_curve = braking_curve_analysis(d, limits, a.k_mn);
  }
  a.limit_poles = sampled_limit_poles(d, a, position_structure);
  a.limit_poles_continuous = continuous_limit_poles(d, a, position_structure);
  a.integrator_correction_z = 0.0;  // 1 - k_ci K_R with k_ci = 1/K_R (2.20, 4.55)

  const double kb = 1.0 / (p.r_a * p.T_a);  // k^T b = k_i b_1 with k_i = 1
  const double u_span = p.u_max - p.u_min();
  a.f_c_max_hz = kb * u_span / (8.0 * p.delta_sh);  // (1.77)
  switching_frequency_warning(p, a);
  const double u_eq = p.phi * limits.n_max;
  a.f_c_at_n_max_hz = u_eq < p.u_max ? kb / (2.0 * p.delta_sh) * (p.u_max - u_eq) *
                                           (u_eq - p.u_min()) / u_span  // (1.76)
                                     : 0.0;
  a.t_hg_max_s = limits.i_max * p.r_a * p.T_a / p.u_max;  // (5.46), k_i = 1
  if (step) {
    const double w1 = std::min(std::abs(d.gains.record.K_w * *step), limits.i_max);
    a.t_hg_step_s = w1 * p.r_a * p.T_a / p.u_max;  // (5.37, 5.63), bounded by (5.46)
    if (position_structure) {
      time_optimal(p, limits, *step, a);
    }
  }
  quantization(d, a);
  sampling_conditions(d, a);
  if (two_mass) {
    blocked_load(d, a);
  }
  return a;
}

}  // namespace slimo::design
