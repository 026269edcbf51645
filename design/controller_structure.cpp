#include "design/controller_structure.hpp"

#include <fmt/format.h>

#include "design/design_error.hpp"

namespace slimo::design {

using plant_models::LinearModel;
using plant_models::PlantKind;
using plant_models::PlantParameters;

namespace {

PlantKind plant_of(firmware::StructurePlant p) {
  switch (p) {
    case firmware::StructurePlant::Rigid:
      return PlantKind::Rigid;
    case firmware::StructurePlant::TwoMass:
      return PlantKind::TwoMass;
    case firmware::StructurePlant::StateSpace:
      break;
  }
  return PlantKind::StateSpace;
}

}  // namespace

const std::vector<StructureInfo>& structures() {
  static const std::vector<StructureInfo> table = [] {
    std::vector<StructureInfo> out;
    for (const auto& e : firmware::kStructures) {
      out.push_back({e.id, e.name, plant_of(e.plant), e.integrator, e.speed_control});
    }
    return out;
  }();
  return table;
}

const StructureInfo& info(Structure s) {
  for (const auto& i : structures()) {
    if (i.structure == s) {
      return i;
    }
  }
  throw DesignError("unknown structure");
}

std::vector<std::string_view> gain_names(Structure s) {
  std::vector<std::string_view> names;
  for (const auto& label : firmware::find_structure(s)->gains) {
    names.push_back(label.name);
  }
  return names;
}

Stage stage_of(const Feedback& f) {
  switch (f.gain.value_or(firmware::Gain::K_nM)) {  // a state's own gain: the speed stage
    case firmware::Gain::K_R:
      return Stage::Integrator;
    case firmware::Gain::K_theta:
      return Stage::Position;
    case firmware::Gain::K_mt:
      return Stage::Torque;
    case firmware::Gain::k_i:
    case firmware::Gain::K_nM:
    case firmware::Gain::K_nL:
    case firmware::Gain::K_w:
      break;
  }
  return Stage::Speed;
}

namespace {

// Inserts the state `speed`m right after `speed`, with d n_m/dt = 2/T_E (n - n_m): the
// pseudo-continuous model of the speed measured by difference over one period (3.8,
// 6.89-6.90). Returns the name of the new state.
std::string add_speed_lag(LinearModel& m, const std::string& speed, double T_E) {
  const Eigen::Index at = m.index_of(speed) + 1;
  const Eigen::Index n = m.order() + 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n), bv = Eigen::VectorXd::Zero(n);
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n);
  const auto map = [at](Eigen::Index i) { return i < at ? i : i + 1; };
  for (Eigen::Index i = 0; i < m.order(); ++i) {
    for (Eigen::Index j = 0; j < m.order(); ++j) {
      A(map(i), map(j)) = m.A(i, j);
    }
    b(map(i)) = m.b(i);
    bv(map(i)) = m.b_v(i);
    c(map(i)) = m.c(i);
  }
  A(at, at - 1) = 2.0 / T_E;
  A(at, at) = -2.0 / T_E;
  std::string name = speed.size() > 1 ? speed + "m" : speed + "_m";
  m.states.insert(m.states.begin() + at, name);
  m.A = A;
  m.b = b;
  m.b_v = bv;
  m.c = c;
  return name;
}

// Appends x_R with dx_R/dt = (w - y)/T_i, T_i = 1 (1.6, 1.10a).
void add_continuous_integrator(LinearModel& m) {
  const Eigen::Index n = m.order();
  LinearModel out;
  out.A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  out.A.topLeftCorner(n, n) = m.A;
  out.A.block(n, 0, 1, n) = -m.c;
  out.b = Eigen::VectorXd::Zero(n + 1);
  out.b.head(n) = m.b;
  out.b_v = Eigen::VectorXd::Zero(n + 1);
  out.b_v.head(n) = m.b_v;
  out.c = Eigen::RowVectorXd::Zero(n + 1);
  out.c.head(n) = m.c;
  out.states = m.states;
  out.states.emplace_back("x_R");
  m = out;
}

// The speed states each structure feeds back, and their gain names.
struct SpeedFeedback {
  std::string state;
  firmware::Gain gain;
};

std::vector<SpeedFeedback> speeds_of(Structure s) {
  switch (s) {
    case Structure::Speed:
    case Structure::Position:
    case Structure::PositionIntegrator:
      return {{"n", firmware::Gain::K_nM}};
    case Structure::TwoMassComplete:
    case Structure::TwoMassPartial:
      return {{"n_M", firmware::Gain::K_nM}, {"n_L", firmware::Gain::K_nL}};
    case Structure::TwoMassLoad:
      return {{"n_L", firmware::Gain::K_nL}};
    case Structure::StateFeedback:
    case Structure::StateFeedbackIntegrator:
      break;
  }
  return {};
}

// A general plant: every state is fed back with the gain K_<state>.
DesignModel state_feedback_model(Structure s, const PlantParameters& p, bool continuous) {
  if (!p.state_space) {
    throw DesignError("a state-feedback structure needs a state-space plant");
  }
  DesignModel d;
  d.integrator = info(s).integrator;
  d.model = *p.state_space;
  for (const auto& state : d.model.states) {
    d.feedback.push_back({std::nullopt, state});
  }
  if (d.integrator && continuous) {
    add_continuous_integrator(d.model);
  }
  if (d.integrator) {
    d.feedback.push_back({firmware::Gain::K_R, "x_R"});
  }
  return d;
}

void check_plant(Structure s, const PlantParameters& p) {
  if (info(s).plant != p.kind) {
    throw DesignError(fmt::format("structure {} needs the {} plant, not {}", info(s).name,
                                  name_of(info(s).plant), name_of(p.kind)));
  }
}

// Speed-control model: the speed alone, driven by w_1 (5.19 with i = w_1).
LinearModel speed_subsystem(const PlantParameters& p) {
  LinearModel m;
  m.A = Eigen::MatrixXd::Zero(1, 1);
  m.b = Eigen::VectorXd::Constant(1, p.phi / p.T_m);
  m.b_v = Eigen::VectorXd::Constant(1, -1.0 / p.T_m);
  m.c = Eigen::RowVectorXd::Ones(1);
  m.states = {"n"};
  return m;
}

LinearModel speed_electromechanical(const PlantParameters& p) {
  LinearModel m = plant_models::electromechanical_model(p);  // i, n, theta
  LinearModel out;
  out.A = m.A.topLeftCorner(2, 2);  // (5.22a)
  out.b = m.b.head(2);
  out.b_v = m.b_v.head(2);
  out.c = Eigen::RowVectorXd::Zero(2);
  out.c(1) = 1.0;  // y = n (5.21)
  out.states = {"i", "n"};
  return out;
}

// Adds the lag states and the feedback list shared by both design models.
DesignModel finish(Structure s, LinearModel m, SpeedModel speed, double T_E, bool continuous) {
  DesignModel d;
  d.integrator = info(s).integrator;
  if (s == Structure::TwoMassComplete) {
    d.feedback.push_back({firmware::Gain::K_mt, "m_t"});
  }
  for (const auto& f : speeds_of(s)) {
    const std::string state =
        speed == SpeedModel::Difference ? add_speed_lag(m, f.state, T_E) : f.state;
    d.feedback.push_back({f.gain, state});
  }
  if (!info(s).speed_control) {
    const bool two_mass = info(s).plant == PlantKind::TwoMass;
    d.feedback.push_back({firmware::Gain::K_theta, two_mass ? "theta_L" : "theta"});
  }
  if (d.integrator && continuous) {
    add_continuous_integrator(m);
    d.feedback.push_back({firmware::Gain::K_R, "x_R"});
  }
  d.model = m;
  return d;
}

}  // namespace

PlantParameters rigid_equivalent(const PlantParameters& p) {
  PlantParameters r = p;
  r.kind = PlantKind::Rigid;
  r.T_m = p.total_mechanical_time_constant();
  r.preset = p.preset + " (rigid equivalent)";
  return r;
}

DesignModel sampled_design_model(Structure s, const PlantParameters& p, SpeedModel speed,
                                 double T_E, plant_models::Load load) {
  check_plant(s, p);
  if (p.kind == PlantKind::StateSpace) {
    return state_feedback_model(s, p, false);
  }
  LinearModel m =
      s == Structure::Speed ? speed_subsystem(p) : plant_models::mechanical_subsystem(p, load);
  DesignModel d = finish(s, m, speed, T_E, false);
  if (d.integrator) {
    d.feedback.push_back({firmware::Gain::K_R, "x_R"});  // appended after discretization (4.39)
  }
  return d;
}

DesignModel continuous_design_model(Structure s, const PlantParameters& p, SpeedModel speed,
                                    double T_E, plant_models::Load load) {
  check_plant(s, p);
  if (p.kind == PlantKind::StateSpace) {
    return state_feedback_model(s, p, true);
  }
  LinearModel m = s == Structure::Speed ? speed_electromechanical(p)
                                        : plant_models::electromechanical_model(p, load);
  return finish(s, m, speed, T_E, true);
}

}  // namespace slimo::design
