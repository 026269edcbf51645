#include "design/design_units.hpp"

#include <string>

#include "plant_models/per_unit_bases.hpp"

namespace slimo::design {

namespace {

struct SiScale {
  double factor = 1.0;
  const char* suffix = "";  // appended to the key: "_A_per_rad"
};

// What one per-unit of each input is in SI, and the current one per-unit of w asks for
// (i = w / k_i, 4.3), for the gains' conversion K_SI = K w_n / X_n.
struct Bases {
  plant_models::PerUnitBases b;
  double command_A = 0.0;  // I_n / k_i
  bool speed_controlled = false;
};

// The gain `name`'s SI scale: A per SI unit of the quantity it multiplies.
SiScale gain_scale(const std::string& name, const Bases& x) {
  const double w = x.command_A;
  if (name == "k_i") {
    return {1.0, ""};  // w per i: a ratio of the same quantity
  }
  if (name == "K_n" || name == "K_nM" || name == "K_nL" || name == "k_mn") {
    return {w / x.b.speed_rad_s, "_A_s_per_rad"};
  }
  if (name == "K_theta" || name == "K_thetaL") {
    return {w / x.b.position_rad, "_A_per_rad"};
  }
  if (name == "K_mt") {
    return {w / x.b.torque_Nm, "_A_per_Nm"};
  }
  // K_R (on x_R) and K_w (on the set point): the controlled quantity's.
  return x.speed_controlled ? SiScale{w / x.b.speed_rad_s, "_A_s_per_rad"}
                            : SiScale{w / x.b.position_rad, "_A_per_rad"};
}

Bases bases(const plant_models::PlantParameters& plant, double k_i, bool speed_controlled) {
  Bases x;
  x.b = plant_models::bases_of(plant);
  x.command_A = x.b.current_A / k_i;
  x.speed_controlled = speed_controlled;
  return x;
}

nlohmann::json gains_in_si(const nlohmann::json& gains, const Bases& x) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, value] : gains.items()) {
    const SiScale s = gain_scale(name, x);
    out[name + s.suffix] = value.get<double>() * s.factor;
  }
  return out;
}

nlohmann::json limits_in_si(const nlohmann::json& limits, const Bases& x) {
  nlohmann::json out = limits;
  const auto convert = [&](const char* key, double factor, const char* suffix) {
    if (out.contains(key)) {
      out[std::string(key) + suffix] = out[key].get<double>() * factor;
      out.erase(key);
    }
  };
  convert("i_max", x.b.current_A, "_A");
  convert("n_max", x.b.speed_rad_s, "_rad_s");
  convert("m_r_max", x.b.torque_Nm, "_Nm");
  const SiScale k = gain_scale("k_mn", x);
  convert("k_mn", k.factor, k.suffix);
  return out;
}

// A segment x_lim = c + p |e| from e_start (2.23-2.27, 5.6.8): c a speed, p a speed per
// position, e_start a position.
nlohmann::json segments_in_si(const nlohmann::json& segments, const Bases& x) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : segments) {
    out.push_back({{"c_rad_s", s["c"].get<double>() * x.b.speed_rad_s},
                   {"p_per_s", s["p"].get<double>() * x.b.speed_rad_s / x.b.position_rad},
                   {"e_start_rad", s["e_start"].get<double>() * x.b.position_rad}});
  }
  return out;
}

// The speed limiter's segments among the limitation poles: their slope and start likewise.
nlohmann::json limit_poles_in_si(nlohmann::json limit_poles, const Bases& x) {
  if (!limit_poles.contains("speed_segments")) {
    return limit_poles;
  }
  for (auto& s : limit_poles["speed_segments"]) {
    s["slope_per_s"] = s["slope"].get<double>() * x.b.speed_rad_s / x.b.position_rad;
    s["e_start_rad"] = s["e_start"].get<double>() * x.b.position_rad;
    s.erase("slope");
    s.erase("e_start");
  }
  return limit_poles;
}

}  // namespace

nlohmann::json gains_in_si(const nlohmann::json& gains, const plant_models::PlantParameters& plant,
                           bool speed_controlled) {
  const double k_i = gains.contains("k_i") ? gains["k_i"].get<double>() : 1.0;
  return gains_in_si(gains, bases(plant, k_i, speed_controlled));
}

nlohmann::json design_json_in_si(const nlohmann::json& per_unit, const DesignResult& d) {
  const Bases x =
      bases(d.request.plant, d.gains.record.k_i, info(d.request.structure).speed_control);
  nlohmann::json out = per_unit;
  out["gains"] = gains_in_si(per_unit["gains"], x);
  if (per_unit.contains("quantization_maxima")) {
    out["quantization_maxima"] = gains_in_si(per_unit["quantization_maxima"], x);
  }
  if (per_unit.contains("limits")) {
    out["limits"] = limits_in_si(per_unit["limits"], x);
  }
  if (per_unit.contains("limit_poles")) {
    out["limit_poles"] = limit_poles_in_si(per_unit["limit_poles"], x);
  }
  if (per_unit.contains("speed_segments")) {
    out["speed_segments"] = segments_in_si(per_unit["speed_segments"], x);
  }
  out["units"] = "si";
  return out;
}

}  // namespace slimo::design
