#include "sil/continuous_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "design/design_error.hpp"
#include "plant_models/rigid_motor_plant.hpp"
#include "sil/run_bounds.hpp"

namespace slimo::sil {

namespace {

using plant_models::AffineDynamics;
using plant_models::LinearEvent;
using plant_models::RigidMotorPlant;
using plant_models::StateRow;
using plant_models::StateVector;

constexpr int kI = 0, kN = 1, kTheta = 2, kXR = 3;
constexpr int kLoopEvents = 0, kFrictionEvents = 10, kChainEvents = 20;

// Decisions of the limiter chain: which limiters saturate (+1/-1/0), the active segment and
// the sign of e (the variable limit depends on |e|).
struct ChainDecisions {
  int speed = 0;
  int current = 0;
  int segment = 0;
  int e_sign = 1;
  bool operator==(const ChainDecisions&) const = default;
};

struct Chain {
  double e = 0.0, e_n = 0.0, lim_n = 0.0, w_n = 0.0, e_1 = 0.0, w_1 = 0.0, xdot_R = 0.0;
};

double value_at(const std::vector<TimedValue>& steps, double t) {
  double v = 0.0;
  for (const auto& s : steps) {
    v = s.t <= t ? s.value : v;
  }
  return v;
}

MetricsSetup metrics_setup(const ContinuousSetup& s) {
  MetricsSetup m;
  m.setpoints = s.setpoints;
  m.torque_step_time = first_torque_step(s.resistant_torque);
  m.counts_per_unit = s.plant.N_cap;
  m.in_position_band = s.recording.in_position_band;
  m.current_limit = s.k_i * s.i_max;
  m.duration = s.duration;
  m.speed_control = s.speed_control;
  return m;
}

class ContinuousRun {
 public:
  explicit ContinuousRun(const ContinuousSetup& s)
      : s_(s),
        rigid_(s.plant, s.friction),
        loop_(s.loop),
        recorder_(s.recording, metrics_setup(s)) {
    n_ = s.integrator ? 4 : 3;
    x_ = StateVector::Zero(n_);
    B_ = StateVector::Zero(n_);
    B_(kI) = rigid_.current_input_gain();
    rigid_.settle_friction(0.0);
    result_ = result_for(s.plant, s.loop, s.setpoints, s.resistant_torque, s.speed_control);
    reference_ = value_at(s.setpoints, 0.0);
    config_ = decide(x_);
    rebuild();
    loop_.on_law_change(plant_, B_, law_, x_);
  }

  SimulationResult run() {
    const auto wall_start = std::chrono::steady_clock::now();
    ProgressReport progress(s_.progress);
    run_until_aborted(result_, [&] {
      record();
      record_instant_if_due();  // t = 0, as the first row
      while (t_ < s_.duration) {
        const double t_end =
            std::min({s_.duration, next_time(s_.resistant_torque), next_time(s_.setpoints),
                      loop_.next_edge(t_), trace_clock_.next()});
        advance_to(t_end);
        t_ = t_end;
        on_time_event();
        record_instant_if_due();  // after the set point or load step of the same instant
        if (!s_.progress.empty()) {
          progress.update(t_, s_.duration);
        }
      }
    });
    result_.metrics = recorder_.finish(t_);
    result_.metrics.load_stick_slip_transitions = rigid_.load_stick_slip_transitions();
    result_.metrics.wall_seconds = seconds_since(wall_start);
    return std::move(result_);
  }

 private:
  // The limiter chain at x, with the decisions taken from x or frozen to `fixed`.
  Chain chain(const StateVector& x, const ChainDecisions* fixed, ChainDecisions& decided) const {
    Chain c;
    const double w = reference_;
    if (s_.speed_control) {
      c.e = w - x(kN);
      c.e_1 = s_.k_w * w - s_.k_n * x(kN);  // (5.23)
    } else {
      c.e = w - x(kTheta);
      c.e_n = s_.k_w * w - s_.k_theta * x(kTheta) + (s_.integrator ? s_.kR_over_Ti * x(kXR) : 0.0);
      decided.e_sign = fixed ? fixed->e_sign : (c.e >= 0.0 ? 1 : -1);
      if (s_.speed_limited) {
        const double a = c.e * decided.e_sign;  // |e| on the frozen side
        int j = 0;
        for (std::size_t k = 1; k < s_.segments.size(); ++k) {
          j = a >= s_.segments[k].e_start ? static_cast<int>(k) : j;
        }
        decided.segment = fixed ? fixed->segment : j;
        const auto& seg = s_.segments[static_cast<std::size_t>(decided.segment)];
        c.lim_n = s_.k_mn * (seg.c + seg.p * a);  // (2.25)
        decided.speed = fixed ? fixed->speed : (c.e_n > c.lim_n ? 1 : c.e_n < -c.lim_n ? -1 : 0);
        c.w_n = decided.speed == 0 ? c.e_n : decided.speed * c.lim_n;
      } else {
        c.w_n = c.e_n;
      }
      c.e_1 = c.w_n - s_.k_n * x(kN);
    }
    const double lim_1 = s_.k_i * s_.i_max;
    decided.current = fixed ? fixed->current : (c.e_1 > lim_1 ? 1 : c.e_1 < -lim_1 ? -1 : 0);
    c.w_1 = decided.current == 0 ? c.e_1 : decided.current * lim_1;
    if (s_.integrator) {
      c.xdot_R = c.e - k_ci() * ((c.e_n - c.w_n) + (c.e_1 - c.w_1));  // (2.10), T_i = 1
    }
    return c;
  }

  double k_ci() const { return s_.k_ci; }

  // A load-torque or set-point step at t_: the configuration is decided anew.
  void on_time_event() {
    const double m_r = value_at(s_.resistant_torque, t_);
    const double reference = value_at(s_.setpoints, t_);
    if (m_r != m_r_ || reference != reference_) {
      m_r_ = m_r;
      reference_ = reference;
      sync_plant();
      rigid_.settle_friction(m_r_);
      config_ = decide(x_);
      rebuild();
      loop_.on_law_change(plant_, B_, law_, x_);
    }
  }

  double next_time(const std::vector<TimedValue>& steps) const {
    double next = std::numeric_limits<double>::infinity();
    for (const auto& m : steps) {
      if (m.t > t_) {
        next = std::min(next, m.t);
      }
    }
    return next;
  }

  ChainDecisions decide(const StateVector& x) const {
    ChainDecisions d;
    (void)chain(x, nullptr, d);
    return d;
  }

  // An affine function of x under the frozen configuration, as (row, constant): exact by
  // evaluation at 0 and at the unit vectors.
  template <class F>
  std::pair<StateRow, double> affine(F value) const {
    StateVector x = StateVector::Zero(n_);
    ChainDecisions unused;
    const double f0 = value(chain(x, &config_, unused));
    StateRow a(n_);
    for (int j = 0; j < n_; ++j) {
      x.setZero();
      x(j) = 1.0;
      a(j) = value(chain(x, &config_, unused)) - f0;
    }
    return {a, f0};
  }

  void sync_plant() { rigid_.state() = x_.head(3); }

  void rebuild() {
    const AffineDynamics p3 = rigid_.dynamics(0.0, m_r_);
    plant_.A = plant_models::StateMatrix::Zero(n_, n_);
    plant_.g = StateVector::Zero(n_);
    plant_.A.topLeftCorner(3, 3) = p3.A;
    plant_.g.head(3) = p3.g;
    if (s_.integrator) {
      const auto [a, b] = affine([](const Chain& c) { return c.xdot_R; });
      plant_.A.row(kXR) = a;
      plant_.g(kXR) = b;
    }
    const auto [a_s, b_s] = affine([](const Chain& c) { return c.w_1; });
    law_.a = a_s;
    law_.a(kI) -= s_.k_i;  // s = w_1(x) - k_i i
    law_.b = b_s;
    chain_events_.clear();
    add_chain_events();
  }

  void add_event(const std::pair<StateRow, double>& f, int direction, int id) {
    LinearEvent e;
    e.a = f.first;
    e.b = f.second;
    e.direction = direction;
    e.id = id;
    chain_events_.push_back(e);
  }

  // Where the configuration changes: a limiter reaching or leaving its limit, e changing
  // sign, |e| crossing a segment corner.
  void add_chain_events() {
    const double lim_1 = s_.k_i * s_.i_max;
    if (config_.current == 0) {
      add_event(affine([lim_1](const Chain& c) { return c.e_1 - lim_1; }), +1, kChainEvents + 0);
      add_event(affine([lim_1](const Chain& c) { return c.e_1 + lim_1; }), -1, kChainEvents + 1);
    } else {
      add_event(affine([lim_1, this](const Chain& c) { return c.e_1 - config_.current * lim_1; }),
                -config_.current, kChainEvents + 2);
    }
    if (s_.speed_control || !s_.speed_limited) {
      return;
    }
    if (config_.speed == 0) {
      add_event(affine([](const Chain& c) { return c.e_n - c.lim_n; }), +1, kChainEvents + 3);
      add_event(affine([](const Chain& c) { return c.e_n + c.lim_n; }), -1, kChainEvents + 4);
    } else {
      add_event(affine([this](const Chain& c) { return c.e_n - config_.speed * c.lim_n; }),
                -config_.speed, kChainEvents + 5);
    }
    add_event(affine([](const Chain& c) { return c.e; }), -config_.e_sign, kChainEvents + 6);
    const auto j = static_cast<std::size_t>(config_.segment);
    const int sign = config_.e_sign;
    if (j + 1 < s_.segments.size()) {
      const double corner = s_.segments[j + 1].e_start;
      add_event(affine([sign, corner](const Chain& c) { return sign * c.e - corner; }), +1,
                kChainEvents + 7);
    }
    if (j > 0) {
      const double corner = s_.segments[j].e_start;
      add_event(affine([sign, corner](const Chain& c) { return sign * c.e - corner; }), -1,
                kChainEvents + 8);
    }
  }

  void advance_to(double t_end) {
    while (t_ < t_end) {
      rate_.count(t_);  // each pass is one event or one cached step
      const AffineDynamics closed = loop_.dynamics(plant_, B_, law_, t_);
      events_.clear();
      loop_.events(plant_, B_, law_, kLoopEvents, events_);
      sync_plant();
      std::vector<LinearEvent> friction;
      rigid_.friction_events(m_r_, kFrictionEvents, friction);
      for (auto& f : friction) {
        StateRow a = StateRow::Zero(n_);
        a.head(3) = f.a;
        f.a = a;
        events_.push_back(f);
      }
      events_.insert(events_.end(), chain_events_.begin(), chain_events_.end());
      propagator_.set_matrix(closed.A);
      using End = plant_models::ExactPropagator::Pass::End;
      const auto pass = propagator_.advance(closed.g, x_, t_end - t_, events_);
      if (pass.end != End::Event) {  // a cached step or the span: no event in it
        t_ = pass.end == End::Span && pass.t == t_end - t_ ? t_end : t_ + pass.t;
        record();
        continue;
      }
      t_ += pass.t;
      sync_plant();
      if (pass.id >= kChainEvents) {
        config_ = next_configuration(pass.id - kChainEvents);
        rebuild();
        loop_.on_law_change(plant_, B_, law_, x_);
      } else if (pass.id >= kFrictionEvents) {
        rigid_.on_friction_event(pass.id - kFrictionEvents, m_r_);
        x_.head(3) = rigid_.state();
        rebuild();
        loop_.on_law_change(plant_, B_, law_, x_);
      } else {
        loop_.on_event(pass.id - kLoopEvents, plant_, B_, law_, x_);
      }
      record();
    }
  }

  // The configuration after a chain event: the event's own change, the rest re-decided.
  ChainDecisions next_configuration(int which) const {
    ChainDecisions c = config_;
    switch (which) {
      case 0:
        c.current = 1;
        break;
      case 1:
        c.current = -1;
        break;
      case 2:
        c.current = 0;
        break;
      case 3:
        c.speed = 1;
        break;
      case 4:
        c.speed = -1;
        break;
      case 5:
        c.speed = 0;
        break;
      case 6:
        c.e_sign = -c.e_sign;
        c.segment = 0;
        break;
      case 7:
        ++c.segment;
        break;
      case 8:
        --c.segment;
        break;
      default:
        break;
    }
    if (which >= 3) {
      // The speed stage or the segment changed e_1 continuously: the current limiter keeps
      // its state unless e_1 is beyond its limit.
      ChainDecisions unused;
      const Chain values = chain(x_, &c, unused);
      const double lim_1 = s_.k_i * s_.i_max;
      if (values.e_1 > lim_1) {
        c.current = 1;
      } else if (values.e_1 < -lim_1) {
        c.current = -1;
      }
    }
    return c;
  }

  void record() {
    recorder_.record([&] { return make_row(); }, loop_.settings().kind != CurrentLoopKind::Ideal,
                     result_);
  }

  // The row of the trace's rate at t_, when t_ is one of its instants (TraceRecording::rate).
  void record_instant_if_due() {
    if (trace_clock_.reached(t_)) {
      recorder_.instant(make_row(), result_);
    }
  }

  TraceRow make_row() {
    ChainDecisions unused;
    const Chain c = chain(x_, &config_, unused);
    TraceRow r;
    r.t = t_;
    r.i = x_(kI);
    r.n = x_(kN);
    r.theta = x_(kTheta);
    r.s = law_.at(x_);
    r.u_eq = loop_.u_eq(plant_, B_, law_, x_);
    r.u = loop_.sliding() ? r.u_eq : loop_.u(plant_, B_, law_, x_, t_);
    r.w1 = c.w_1;
    r.reference = reference_;
    r.e_n = c.e_n;
    r.w_n = c.w_n;
    r.e_1 = c.e_1;
    r.x_R = s_.integrator ? x_(kXR) : 0.0;
    r.speed_limited = config_.speed != 0;
    r.current_limited = config_.current != 0;
    r.sliding = loop_.sliding();
    return r;
  }

  const ContinuousSetup& s_;
  RigidMotorPlant rigid_;
  HysteresisCurrentLoop loop_;
  plant_models::ExactPropagator propagator_;
  int n_ = 4;
  StateVector x_;
  StateVector B_;
  AffineDynamics plant_;
  SwitchingLaw law_;
  ChainDecisions config_;
  std::vector<LinearEvent> chain_events_, events_;
  double t_ = 0.0;
  double m_r_ = 0.0;
  double reference_ = 0.0;
  RunRecorder recorder_;
  TraceClock trace_clock_{s_.recording.rate};
  SimulationResult result_;
  EventRateGuard rate_;
};

}  // namespace

ContinuousSetup continuous_setup(const design::DesignResult& d,
                                 const std::vector<design::SpeedLimitSegment>& segments,
                                 double k_mn, double i_max) {
  if (!d.continuous_gains || d.request.plant.kind != plant_models::PlantKind::Rigid) {
    throw design::DesignError(
        "the continuous modes run the chapter-1 regulator of the rigid plant: design it with "
        "--method continuous (or pseudo-continuous)");
  }
  const auto& g = *d.continuous_gains;
  ContinuousSetup s;
  s.plant = d.request.plant;
  const auto& info = design::info(d.request.structure);
  s.speed_control = info.speed_control;
  s.integrator = info.integrator;
  s.k_i = g.record.k_i;
  s.k_n = g.record.K_nM;
  s.k_theta = g.record.K_theta;  // 0 for the speed structure
  s.kR_over_Ti = g.record.K_R;   // 0 without integrator
  s.k_w = g.record.K_w;
  double fastest = 0.0;
  for (const auto& p : d.closed_loop_poles) {
    fastest = std::max(fastest, std::abs(p));
  }
  // SliMoDeSi's choice (7.4.2): the correction pole -k_ci k_R/T_i twice as fast as the others.
  s.k_ci = s.kR_over_Ti > 0.0 ? 2.0 * fastest / s.kR_over_Ti : 0.0;
  s.i_max = i_max;
  s.speed_limited = !segments.empty() && !s.speed_control;
  s.k_mn = k_mn;
  s.segments = segments;
  return s;
}

SimulationResult run_continuous(const ContinuousSetup& setup) {
  return ContinuousRun(setup).run();
}

}  // namespace slimo::sil
