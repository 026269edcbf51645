#include "design/design_report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "design/polynomial.hpp"

namespace slimo::design {

using nlohmann::json;

json poles_json(const Roots& poles) {
  json out = json::array();
  for (const auto& p : poles) {
    out.push_back(std::isfinite(p.real()) ? json::array({p.real(), p.imag()})
                                          : json::array({nullptr, 0.0}));
  }
  return out;
}

namespace {

json gains_json(const Gains& g) {
  json out = json::object();
  for (const auto& [name, value] : g.named()) {
    out[name] = value;
  }
  return out;
}

json braking_curve_json(const BrakingCurveAnalysis& b) {
  json points = json::array();
  for (const auto& p : b.points) {
    points.push_back({{"n_lim", p.n_lim},
                      {"e", p.e},
                      {"slope", p.slope},
                      {"poles", poles_json(p.s)},
                      {"stable", p.stable}});
  }
  return {{"braking_current", b.braking_current},
          {"deceleration", b.deceleration},
          {"braking_error", b.braking_error},
          {"landing_speed", b.landing_speed},
          {"landing_error", b.landing_error},
          {"stable_down_to", b.stable_down_to},
          {"points", points}};
}

json limitation_json(const std::vector<LimitationPoles>& all) {
  json out = json::object();
  json segments = json::array();
  for (const auto& l : all) {
    if (l.limiter == "current") {
      out["current"] = poles_json(l.s);
    } else if (l.slope == 0.0 && !out.contains("speed")) {
      out["speed"] = poles_json(l.s);  // fixed limit, or the flat top segment
    }
    if (l.limiter == "speed") {
      segments.push_back({{"e_start", l.e_start}, {"slope", l.slope}, {"poles", poles_json(l.s)}});
    }
  }
  out["speed_segments"] = segments;
  return out;
}

std::string list(const Roots& poles) {
  std::string out;
  for (const auto& p : poles) {
    out += out.empty() ? "" : ", ";
    out += std::isfinite(p.real()) ? format_pole(p) : "-inf";
  }
  return out.empty() ? "(none)" : out;
}

}  // namespace

json design_json(const DesignResult& d, const DesignAnalysis& a, const Limits& limits) {
  const auto& r = d.request;
  json plant = json::object();
  for (const auto* pd : plant_models::parameters_of(r.plant.kind)) {
    plant[std::string(pd->name)] = plant_models::get_parameter(r.plant, *pd);
  }
  json out = {
      {"plant",
       {{"preset", r.plant.preset}, {"kind", name_of(r.plant.kind)}, {"parameters", plant}}},
      {"structure", info(r.structure).name},
      {"method", name_of(r.method)},
      {"speed_model", name_of(d.speed_model)},
      {"design_model", r.rigid_design_model ? "rigid" : "elastic"},
      {"te", r.T_E},
      {"kw_mode", describe(r.kw)},
      {"poles", poles_json(r.poles)},
      {"pole_rule",
       {{"rule", r.pole_choice.rule},
        {"scale", r.pole_choice.scale},
        {"reason", r.pole_choice.reason}}},
      {"gains", gains_json(d.gains)},
      {"closed_loop_poles", poles_json(d.closed_loop_poles)},
      {"resulting_poles", poles_json(d.resulting_poles)},
      {"sampled_closed_loop_poles", poles_json(d.sampled_closed_loop_poles)},
      {"kw_cancelled_pole", d.K_w_pole != 0.0 ? json(d.K_w_pole) : json(nullptr)},
      {"limits",
       {{"i_max", limits.i_max},
        {"speed_limit", name_of(limits.speed_limit)},
        {"n_max", limits.n_max},
        {"m_r_max", limits.m_r_max},
        {"k_mn", a.k_mn}}},
      {"limit_poles", limitation_json(a.limit_poles)},
      {"integrator_correction_z", a.integrator_correction_z},
      {"switching", {{"f_c_max_hz", a.f_c_max_hz}, {"f_c_at_n_max_hz", a.f_c_at_n_max_hz}}},
      {"t_hg_max_s", a.t_hg_max_s},
      {"command_noise_bound", a.command_noise_bound},
  };
  if (d.continuous_gains) {
    out["continuous_gains"] = gains_json(*d.continuous_gains);
  }
  if (r.plant.kind == plant_models::PlantKind::StateSpace) {
    for (const char* motor_only : {"limits", "limit_poles", "integrator_correction_z", "switching",
                                   "t_hg_max_s", "command_noise_bound"}) {
      out.erase(motor_only);
    }
    out["plant"]["states"] = r.plant.state_space->states;
    out["warnings"] = a.warnings;
    return out;
  }
  if (d.continuous_gains) {
    out["limit_poles_continuous"] = limitation_json(a.limit_poles_continuous);
  }
  if (a.t_hg_step_s) {
    out["t_hg_step_s"] = *a.t_hg_step_s;
  }
  if (a.braking_curve) {
    out["braking_curve"] = braking_curve_json(*a.braking_curve);
  }
  if (a.time_optimal_bound) {
    out["time_optimal_bound_s"] = a.time_optimal_bound->time_s;
    out["time_optimal_bound_model"] = bound_model(a.time_optimal_bound->rigid_equivalent);
  }
  json maxima = json::object();
  for (const auto& [name, value] : a.quantization_maxima) {
    maxima[name] = value;
  }
  out["quantization_maxima"] = maxima;
  json segments = json::array();
  for (const auto& s : a.segments) {
    segments.push_back({{"e_start", s.e_start}, {"c", s.c}, {"p", s.p}});
  }
  out["speed_segments"] = segments;
  if (a.eigenfrequencies) {
    const auto& f = *a.eigenfrequencies;
    out["eigenfrequencies"] = {{"omega_0", f.omega_0},   {"omega_0M", f.omega_0M},
                               {"omega_0L", f.omega_0L}, {"delta_0", f.delta_0},
                               {"delta_0M", f.delta_0M}, {"delta_0L", f.delta_0L},
                               {"omega", f.omega},       {"omega_M", f.omega_M},
                               {"omega_L", f.omega_L},   {"alpha_t", r.plant.alpha_t()}};
    out["blocked_load_poles"] = poles_json(a.blocked_load_poles);
    out["blocked_load_poles_physical_damping"] = poles_json(a.blocked_load_poles_physical);
    if (d.continuous_gains) {
      out["blocked_load_poles_continuous"] = poles_json(a.blocked_load_poles_continuous);
    }
  }
  out["warnings"] = a.warnings;
  return out;
}

std::string design_text(const DesignResult& d, const DesignAnalysis& a, const Limits& limits) {
  const auto& r = d.request;
  std::string out;
  const auto add = [&out](const std::string& s) { out += s + "\n"; };
  add(fmt::format("slimo design: {} plant ({}), structure {}, {} design, T_E = {:.6g} ms",
                  name_of(r.plant.kind), r.plant.preset, info(r.structure).name, name_of(r.method),
                  r.T_E * 1e3));
  add(fmt::format("  speed model: {}{}", name_of(d.speed_model),
                  d.speed_model == SpeedModel::Difference
                      ? " (measured by difference, pseudo-continuous lag 2/T_E, 3.8)"
                      : " (instantaneous)"));
  if (r.rigid_design_model) {
    add("  gains designed on the rigid equivalent (T_m = T_M + T_L), run on the elastic axis");
  }
  add(fmt::format("  imposed poles [rad/s]: {}", list(r.poles)));
  add(fmt::format("    chosen: {}", r.pole_choice.reason));
  add("");
  add(r.plant.kind == plant_models::PlantKind::StateSpace
          ? "Gains of the digital state feedback u = -K x + K_w w:"
          : "Gains of the digital controller (current loop analog, k_i = 1):");
  for (const auto& [name, value] : d.gains.named()) {
    add(fmt::format("  {:<9} = {:.6g}", name, value));
  }
  add(fmt::format("  K_w from: {}", describe(r.kw)));
  if (d.continuous_gains) {
    add("Continuous coefficients (chapter 1):");
    for (const auto& [name, value] : d.continuous_gains->named()) {
      add(fmt::format("  {:<10} = {:.6g}", name, value));
    }
  }
  add("");
  add(fmt::format("Closed-loop poles [rad/s]: {}", list(d.closed_loop_poles)));
  add(fmt::format("  not imposed: {}", list(d.resulting_poles)));
  if (r.method != Method::Sampled) {
    add(fmt::format("  of the sampled loop that runs (ln z / T_E): {}",
                    list(d.sampled_closed_loop_poles)));
  }
  if (r.plant.kind == plant_models::PlantKind::StateSpace) {
    for (const auto& w : a.warnings) {
      add("warning: " + w);
    }
    return out;
  }
  add("");
  add("In limitation (sampled loop, 4.53a; corrected integrator at z_0 = 1 - K_R/K_R = 0, 4.55):");
  for (const auto& l : a.limit_poles) {
    add(fmt::format("  {} limiter{}: {}", l.limiter,
                    l.limiter == "speed" ? fmt::format(" (segment from |e| = {:.4g}, slope {:.4g})",
                                                       l.e_start, l.slope)
                                         : std::string(),
                    list(l.s)));
  }
  if (const auto& b = a.braking_curve) {
    add(
        fmt::format("  braking curve (5.93), i_b = {:.4g}: braking from n_max at |e| = {:.4g}, "
                    "landing within a sample below n = {:.4g} (|e| = {:.3g}); tangent loops "
                    "(5.95) stable down to |e| = {:.3g}:",
                    b->braking_current, b->braking_error, b->landing_speed, b->landing_error,
                    b->stable_down_to));
    for (const auto& point : b->points) {
      add(fmt::format("    n_lim = {:<8.4g} |e| = {:<9.4g} slope {:<8.4g} {}{}", point.n_lim,
                      point.e, point.slope, list(point.s), point.stable ? "" : "  (unstable)"));
    }
  }
  for (const auto& l : a.limit_poles_continuous) {
    add(fmt::format("  continuous (2.44), {} limiter, slope {:.4g}: {}", l.limiter, l.slope,
                    list(l.s)));
  }
  if (!a.segments.empty()) {
    add(fmt::format("Speed-limit segments (k_mn = {:.5g}, i_max = {}, m_r,max = {}):", a.k_mn,
                    limits.i_max, limits.m_r_max));
    for (const auto& s : a.segments) {
      add(fmt::format("  |e| >= {:<9.4g} n_lim = {:.5g} + {:.5g} |e|", s.e_start, s.c, s.p));
    }
  }
  add("");
  add(fmt::format("Switching frequency: f_c,max = {:.0f} Hz (1.77), {:.0f} Hz at n = n_max (1.76)",
                  a.f_c_max_hz, a.f_c_at_n_max_hz));
  add(fmt::format("Time out of sliding mode: t_hg <= {:.3g} ms at the current limit (5.46){}",
                  a.t_hg_max_s * 1e3,
                  a.t_hg_step_s
                      ? fmt::format(", {:.3g} ms for the step (5.63)", *a.t_hg_step_s * 1e3)
                      : std::string()));
  if (a.time_optimal_bound) {
    add(fmt::format(
        "Time-optimal bound of the step: {:.1f} ms ({}; bang-bang at i_max{}, the "
        "current's rise included)",
        a.time_optimal_bound->time_s * 1e3,
        a.time_optimal_bound->rigid_equivalent ? "the rigid equivalent T_M + T_L" : "rigid drive",
        limits.speed_limit != SpeedLimitMode::None ? " and n_max" : ""));
  }
  add(fmt::format("Command noise from encoder quantization: u_q,max = {:.3g} % (6.102)",
                  a.command_noise_bound * 100));
  std::string maxima;
  for (const auto& [name, value] : a.quantization_maxima) {
    maxima += fmt::format("{}{} <= {:.4g}", maxima.empty() ? "" : ", ", name, value);
  }
  add(fmt::format("Quantization maxima (5.4.6, 6.96): {}", maxima));
  if (a.eigenfrequencies) {
    const auto& f = *a.eigenfrequencies;
    add(
        fmt::format("Axis: omega_0 = {:.4g}, omega_0M = {:.4g}, omega_0L = {:.4g} rad/s, "
                    "alpha_t = {:.4g} (6.56-6.66)",
                    f.omega_0, f.omega_0M, f.omega_0L, r.plant.alpha_t()));
    add(fmt::format("Load blocked by stiction (6.9, 6.10.6): {}", list(a.blocked_load_poles)));
    add(fmt::format("  with the physical alpha_t held instead of delta_0: {}",
                    list(a.blocked_load_poles_physical)));
    if (d.continuous_gains) {
      add(fmt::format("  continuous sliding mode (6.84): {}",
                      list(a.blocked_load_poles_continuous)));
    }
  }
  for (const auto& w : a.warnings) {
    add("warning: " + w);
  }
  return out;
}

}  // namespace slimo::design
