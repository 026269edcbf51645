#include "design/controller_design.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "design/design_error.hpp"
#include "design/pole_placement.hpp"
#include "design/polynomial.hpp"
#include "design/zero_order_hold.hpp"

namespace slimo::design {

using plant_models::PlantKind;
using plant_models::PlantParameters;

template <typename Self, typename Visit>
void Gains::each(Self& self, Visit&& visit) {
  const auto shown = [&self](std::string_view name) {
    return self.continuous ? continuous_gain_name(name) : std::string(name);
  };
  for (auto& [state, value] : self.states) {
    if (visit(shown("K_" + state), value)) {
      return;
    }
  }
  for (const auto& label : firmware::find_structure(self.structure)->gains) {
    if (visit(shown(label.name), self.record[label.gain])) {
      return;
    }
  }
}

double Gains::of(const Feedback& f) const {
  if (f.gain) {
    return record[*f.gain];
  }
  for (const auto& [state, value] : states) {
    if (state == f.state) {
      return value;
    }
  }
  throw DesignError(fmt::format("internal: no gain for the state {}", f.state));
}

void Gains::set(const Feedback& f, double value) {
  if (f.gain) {
    record[*f.gain] = value;
    return;
  }
  for (auto& [state, v] : states) {
    if (state == f.state) {
      v = value;
      return;
    }
  }
  states.emplace_back(f.state, value);
}

std::vector<NamedGain> Gains::named() const {
  std::vector<NamedGain> out;
  each(*this, [&out](std::string name, double value) {
    out.emplace_back(std::move(name), value);
    return false;
  });
  return out;
}

double* Gains::find(std::string_view name) {
  double* found = nullptr;
  each(*this, [&](const std::string& shown, double& value) {
    found = shown == name ? &value : nullptr;
    return found != nullptr;
  });
  return found;
}

const double* Gains::find(std::string_view name) const {
  return const_cast<Gains&>(*this).find(name);
}

std::string Gains::names() const {
  std::string out;
  for (const auto& [name, value] : named()) {
    out += (out.empty() ? "" : ", ") + name;
  }
  return out;
}

Complex to_continuous(const Complex& z, double T_E) {
  if (std::abs(z) == 0.0) {
    return {-std::numeric_limits<double>::infinity(), 0.0};
  }
  const Complex s = std::log(z) / T_E;
  return {s.real(), z.imag() == 0.0 && z.real() > 0.0 ? 0.0 : s.imag()};
}

Roots to_continuous(const Roots& z, double T_E) {
  Roots s;
  for (const auto& p : z) {
    s.push_back(to_continuous(p, T_E));
  }
  sort_roots(s);
  return s;
}

namespace {

// The reduced model discretized (4.36-4.38) with the digital integrator appended (4.39-4.42).
SampledLoop discretize(const DesignModel& dm, double T_E) {
  const auto& m = dm.model;
  const Eigen::Index ns = m.order();
  Eigen::MatrixXd B(ns, 2);
  B << m.b, m.b_v;
  const DiscreteModel d = zero_order_hold(m.A, B, T_E);
  const Eigen::Index n = ns + (dm.integrator ? 1 : 0);
  SampledLoop loop;
  loop.T_E = T_E;
  loop.F = Eigen::MatrixXd::Identity(n, n);
  loop.F.topLeftCorner(ns, ns) = d.F;
  loop.h = Eigen::VectorXd::Zero(n);
  loop.h.head(ns) = d.H.col(0);
  loop.h_v = Eigen::VectorXd::Zero(n);
  loop.h_v.head(ns) = d.H.col(1);
  loop.h_w = Eigen::VectorXd::Zero(n);
  loop.c = Eigen::RowVectorXd::Zero(n);
  loop.c.head(ns) = m.c;
  loop.states = m.states;
  if (dm.integrator) {
    loop.F.block(ns, 0, 1, ns) = -m.c;  // x_R[k+1] = x_R[k] + w[k] - y[k] (4.39)
    loop.h_w(ns) = 1.0;
    loop.states.emplace_back("x_R");
  }
  loop.feedback = dm.feedback;
  loop.k = Eigen::RowVectorXd::Zero(n);
  return loop;
}

Eigen::Index index_in(const std::vector<std::string>& states, const std::string& name) {
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i] == name) {
      return static_cast<Eigen::Index>(i);
    }
  }
  throw DesignError(fmt::format("internal: state {} missing from the design model", name));
}

// Gain vector entry of a fed-back quantity: K_R multiplies -x_R in k^T = [k_s^T, -K_R] (1.7).
double sign_of(const Feedback& f) {
  return f.gain == firmware::Gain::K_R ? -1.0 : 1.0;
}

void fill_feedback_row(SampledLoop& loop, const Gains& gains) {
  loop.k.setZero();
  for (const auto& f : loop.feedback) {
    loop.k(index_in(loop.states, f.state)) = sign_of(f) * gains.of(f);
  }
}

std::vector<ImposedGain> zero_for_unmeasured(const std::vector<std::string>& states,
                                             const std::vector<Feedback>& feedback,
                                             Eigen::Index skip) {
  std::vector<ImposedGain> imposed;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(states.size()); ++i) {
    bool fed = i == skip;
    for (const auto& f : feedback) {
      fed = fed || f.state == states[static_cast<std::size_t>(i)];
    }
    if (!fed) {
      imposed.push_back({i, 0.0});
    }
  }
  return imposed;
}

SpeedModel default_speed_model(const DesignRequest& r) {
  if (r.speed_model) {
    return *r.speed_model;
  }
  // The chapter-6 designs model the speed measured by difference (6.89-6.90); the chapter-5
  // designs assume the instantaneous speed. The continuous designs of 6.8 also do.
  return r.plant.kind == PlantKind::TwoMass && r.method == Method::Sampled ? SpeedModel::Difference
                                                                           : SpeedModel::Ideal;
}

void check_request(const DesignRequest& r) {
  if (!(r.T_E > 0.0) || !std::isfinite(r.T_E)) {
    throw DesignError(fmt::format("T_E = {} s is out of range: it must be finite and > 0", r.T_E));
  }
  for (const auto& p : r.poles) {
    if (!(p.real() < 0.0)) {
      throw DesignError(
          fmt::format("pole {} is not stable: every imposed pole needs Re < 0", format_pole(p)));
    }
  }
  if (r.rigid_design_model && r.structure != Structure::TwoMassLoad) {
    throw DesignError("--design-model rigid applies to the two-mass-load structure only");
  }
}

// The slowest real pole among `poles` (s-plane), for the zi / pi choices without P.
double slowest_real_pole(const Roots& poles) {
  double slowest = -std::numeric_limits<double>::infinity();
  for (const auto& p : poles) {
    if (p.imag() == 0.0 && p.real() < 0.0 && std::isfinite(p.real())) {
      slowest = std::max(slowest, p.real());
    }
  }
  if (!std::isfinite(slowest)) {
    throw DesignError(
        "k_w: the closed loop has no real stable pole to cancel; give zi:P, pi:P "
        "or a number with --kw");
  }
  return slowest;
}

struct Placed {
  Gains gains;
  Roots closed_loop_poles;
  Roots resulting_poles;
};

// k_i = 1 is the analog current feedback of the motor plants (1.38, 4.11); a general
// state-space plant has no current loop.
bool has_current_loop(const PlantParameters& p) {
  return p.kind != PlantKind::StateSpace;
}

Placed place_sampled(Structure structure, const DesignModel& dm, SampledLoop& loop,
                     const Roots& poles, double T_E, bool current_loop) {
  // Placement in the delta-operator form (F - 1)/T_E, h/T_E with poles (z - 1)/T_E: the same
  // gains as in z, far better conditioned when T_E is small against the dynamics.
  const Eigen::Index n = loop.F.rows();
  const Eigen::MatrixXd A_delta = (loop.F - Eigen::MatrixXd::Identity(n, n)) / T_E;
  const Eigen::VectorXd b_delta = loop.h / T_E;
  Roots delta_poles;
  for (const auto& p : poles) {
    delta_poles.push_back((std::exp(p * T_E) - 1.0) / T_E);  // z = e^{p T_E}
  }
  const auto imposed = zero_for_unmeasured(loop.states, dm.feedback, -1);
  PlacementResult r;
  try {
    r = place_state_feedback(A_delta, b_delta, delta_poles, imposed);
  } catch (const DesignError&) {
    if (is_controllable(A_delta, b_delta)) {
      throw;
    }
    Roots z;  // name the uncontrollable modes in the s-plane, as the poles were given
    for (const auto& d : uncontrollable_modes(A_delta, b_delta)) {
      z.push_back(1.0 + d * T_E);
    }
    std::string modes;
    for (const auto& s : to_continuous(z, T_E)) {
      modes += (modes.empty() ? "" : ", ") + format_pole(s);
    }
    throw DesignError(fmt::format(
        "the sampled system is not controllable (Q_c (1.35) is singular; uncontrollable modes "
        "at s = {}) and the free coefficients cannot impose the chosen poles",
        modes));
  }
  Placed out;
  out.gains.structure = structure;
  out.gains.record.k_i = current_loop ? 1.0 : 0.0;
  for (const auto& f : dm.feedback) {
    out.gains.set(f, sign_of(f) * r.k(index_in(loop.states, f.state)));
  }
  loop.k = r.k;
  out.closed_loop_poles = to_continuous(eigenvalues(loop.closed_loop()), T_E);
  Roots z;
  for (const auto& d : r.resulting_poles) {
    z.push_back(1.0 + d * T_E);
  }
  out.resulting_poles = to_continuous(z, T_E);
  return out;
}

void check_resulting_stable(const Roots& resulting) {
  for (const auto& p : resulting) {
    if (!(p.real() < 0.0)) {
      throw DesignError(fmt::format(
          "the design is unstable: the non-imposed pole {} (rad/s) has Re >= 0; choose other "
          "poles",
          format_pole(p)));
    }
  }
}

// K_w for the sampled loop of `result` (4.46, 5.134-5.136, zero static error otherwise);
// records the cancelled pole in result.K_w_pole.
double sampled_reference_gain(DesignResult& result, const DesignModel& dm) {
  const SampledLoop& loop = result.loop;
  const auto& kw = result.request.kw;
  if (!dm.integrator) {
    return sampled_static_reference_gain(loop.closed_loop(), loop.h, loop.c);
  }
  const double K_R = result.gains.record.K_R;
  const double T_E = loop.T_E;
  switch (kw.kind) {
    case ReferenceGainChoice::Kind::IntegratorAtRest: {
      const Eigen::Index ns = loop.F.rows() - 1;
      return sampled_integrator_at_rest_reference_gain(
          loop.F.topLeftCorner(ns, ns), loop.h.head(ns), loop.c.head(ns), loop.k.head(ns));
    }
    case ReferenceGainChoice::Kind::CancelSampled: {
      const double P =
          kw.pole_given ? kw.value : slowest_real_pole(result.sampled_closed_loop_poles);
      result.K_w_pole = P;
      return K_R / (1.0 - std::exp(P * T_E));  // (4.46)
    }
    case ReferenceGainChoice::Kind::CancelContinuous: {
      const double P =
          kw.pole_given ? kw.value : slowest_real_pole(result.sampled_closed_loop_poles);
      result.K_w_pole = P;
      return -K_R / (P * T_E);  // (1.58) with k_R/T_i = K_R/T_E (3.21c)
    }
    case ReferenceGainChoice::Kind::Value:
      return kw.value;
  }
  return 0.0;
}

DesignResult design_sampled(const DesignRequest& r, SpeedModel speed) {
  DesignResult result;
  result.request = r;
  result.speed_model = speed;
  const Structure s = r.rigid_design_model ? Structure::PositionIntegrator : r.structure;
  const PlantParameters plant = r.rigid_design_model ? rigid_equivalent(r.plant) : r.plant;
  const DesignModel dm = sampled_design_model(s, plant, speed, r.T_E);
  SampledLoop loop = discretize(dm, r.T_E);
  Placed placed = place_sampled(s, dm, loop, r.poles, r.T_E, has_current_loop(r.plant));
  result.resulting_poles = placed.resulting_poles;
  if (r.rigid_design_model) {
    // Gains of the rigid equivalent run on the elastic axis (6.14.2, columns a', b', c').
    const firmware::GainRecord<double>& rigid = placed.gains.record;
    Gains elastic;
    elastic.structure = r.structure;
    elastic.record.k_i = 1.0;
    elastic.record.K_nL = rigid.K_nM;
    elastic.record.K_theta = rigid.K_theta;
    elastic.record.K_R = rigid.K_R;
    placed.gains = elastic;
    loop = sampled_loop(r.structure, r.plant, speed, r.T_E, elastic);
    placed.closed_loop_poles = to_continuous(eigenvalues(loop.closed_loop()), r.T_E);
  } else {
    check_resulting_stable(placed.resulting_poles);
  }
  result.gains = placed.gains;
  result.closed_loop_poles = placed.closed_loop_poles;
  result.sampled_closed_loop_poles = placed.closed_loop_poles;
  result.loop = loop;
  const DesignModel evaluated = sampled_design_model(r.structure, r.plant, speed, r.T_E);
  result.gains.record.K_w = sampled_reference_gain(result, evaluated);
  return result;
}

// Removes one pole at the origin (the switching surface, 1.19) from the poles of A*.
Roots without_origin(Roots poles) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < poles.size(); ++i) {
    if (std::abs(poles[i]) < std::abs(poles[best])) {
      best = i;
    }
  }
  if (!poles.empty()) {
    poles.erase(poles.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return poles;
}

double continuous_reference_gain(DesignResult& result, const DesignModel& dm,
                                 const Eigen::RowVectorXd& k) {
  const DesignRequest& r = result.request;
  const auto& m = dm.model;
  if (!dm.integrator) {
    return static_reference_gain(m.A, m.b, m.c, k);  // (1.50)
  }
  const Eigen::Index ns = m.order() - 1;
  const double kR_over_Ti = -k(ns);
  switch (r.kw.kind) {
    case ReferenceGainChoice::Kind::IntegratorAtRest:
      return integrator_at_rest_reference_gain(m.A.topLeftCorner(ns, ns), m.b.head(ns),
                                               m.c.head(ns), k.head(ns));  // (1.57)
    case ReferenceGainChoice::Kind::CancelContinuous: {
      const double P = r.kw.pole_given ? r.kw.value : slowest_real_pole(result.closed_loop_poles);
      result.K_w_pole = P;
      return -kR_over_Ti / P;  // (1.58)
    }
    case ReferenceGainChoice::Kind::CancelSampled:
    case ReferenceGainChoice::Kind::Value:
      break;  // set on the digital gains, see design_continuous
  }
  return std::numeric_limits<double>::quiet_NaN();
}

DesignResult design_continuous(const DesignRequest& r, SpeedModel speed) {
  DesignResult result;
  result.request = r;
  result.speed_model = speed;
  const DesignModel dm = continuous_design_model(r.structure, r.plant, speed, r.T_E);
  const auto& m = dm.model;
  const PlacementResult placed = place_switching_law(
      m.A, m.b, r.poles, zero_for_unmeasured(m.states, dm.feedback, 0));  // k_1 = k_i = 1
  check_resulting_stable(placed.resulting_poles);
  result.resulting_poles = placed.resulting_poles;
  result.closed_loop_poles = without_origin(placed.closed_loop_poles);
  Gains continuous;
  continuous.structure = r.structure;
  continuous.continuous = true;
  continuous.record.k_i = has_current_loop(r.plant) ? placed.k(0) : 0.0;
  for (const auto& f : dm.feedback) {
    continuous.set(f, sign_of(f) * placed.k(m.index_of(f.state)));
  }
  // Digital gains: used as they are, or corrected by (3.21).
  const bool pseudo = r.method == Method::PseudoContinuous;
  const double K_R = dm.integrator ? continuous.record.K_R * r.T_E : 0.0;  // (3.21c)
  Gains digital;
  digital.structure = r.structure;
  digital.record.k_i = has_current_loop(r.plant) ? 1.0 : 0.0;
  for (const auto& f : dm.feedback) {
    const bool integrator = f.gain == firmware::Gain::K_R;
    double value = integrator ? K_R : continuous.of(f);
    if (pseudo && !integrator) {
      value += K_R / 2.0 * m.c(m.index_of(f.state));  // K_s = k_s + K_R/2 c_s (3.21a)
    }
    digital.set(f, value);
  }
  result.gains = digital;
  result.loop = sampled_loop(r.structure, r.plant, speed, r.T_E, digital);
  result.sampled_closed_loop_poles = to_continuous(eigenvalues(result.loop.closed_loop()), r.T_E);
  const double k_w = continuous_reference_gain(result, dm, placed.k);
  const double correction = pseudo && dm.integrator ? K_R / 2.0 : 0.0;  // (3.21b)
  if (std::isnan(k_w)) {
    const DesignModel evaluated = sampled_design_model(r.structure, r.plant, speed, r.T_E);
    result.gains.record.K_w = sampled_reference_gain(result, evaluated);
    continuous.record.K_w = result.gains.record.K_w - correction;
  } else {
    continuous.record.K_w = k_w;
    result.gains.record.K_w = k_w + correction;
  }
  result.continuous_gains = continuous;
  return result;
}

}  // namespace

std::string continuous_gain_name(std::string_view gain) {
  if (gain == name_of(firmware::Gain::K_R)) {
    return "kR_over_Ti";
  }
  std::string out(gain);
  out[0] = 'k';
  return out;
}

SampledLoop sampled_loop(Structure s, const PlantParameters& plant, SpeedModel speed, double T_E,
                         const Gains& gains, plant_models::Load load) {
  SampledLoop loop = discretize(sampled_design_model(s, plant, speed, T_E, load), T_E);
  fill_feedback_row(loop, gains);
  return loop;
}

DesignResult design_controller(const DesignRequest& request) {
  check_request(request);
  if (const auto problem = plant_models::validate(request.plant)) {
    throw DesignError(*problem);
  }
  const SpeedModel speed = default_speed_model(request);
  return request.method == Method::Sampled ? design_sampled(request, speed)
                                           : design_continuous(request, speed);
}

}  // namespace slimo::design
