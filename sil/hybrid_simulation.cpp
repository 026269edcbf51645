#include "sil/hybrid_simulation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "hal/host/host_hal.hpp"
#include "plant_models/switched_plant.hpp"
#include "sil/run_bounds.hpp"

namespace slimo::sil {

namespace {

using plant_models::AffineDynamics;
using plant_models::LinearEvent;
using plant_models::SwitchedPlant;

constexpr int kLoopEvents = 0;       // ids 0..2: current loop
constexpr int kFrictionEvents = 10;  // ids 10..12: stick and slip

double value_at(const std::vector<TimedValue>& steps, double t, double before) {
  double v = before;
  for (const auto& s : steps) {
    if (s.t <= t) {
      v = s.value;
    }
  }
  return v;
}

double next_change(const std::vector<TimedValue>& steps, double t) {
  double next = std::numeric_limits<double>::infinity();
  for (const auto& s : steps) {
    if (s.t > t) {
      next = std::min(next, s.t);
    }
  }
  return next;
}

MetricsSetup metrics_setup(const HybridSetup& s) {
  MetricsSetup m;
  m.setpoints = s.setpoints;
  m.torque_step_time = first_torque_step(s.resistant_torque);
  m.counts_per_unit = s.plant.N_cap;
  m.in_position_band = s.recording.in_position_band;
  m.current_limit = static_cast<double>(s.parameters.gains.k_i * s.parameters.i_max);
  // The ideal loop holds the current on the surface: no ripple.
  m.k_i = s.loop.kind == CurrentLoopKind::Ideal ? 0.0 : static_cast<double>(s.parameters.gains.k_i);
  m.duration = s.duration;
  m.speed_control = firmware::is_speed_control(s.parameters.structure);
  return m;
}

class HybridRun {
 public:
  explicit HybridRun(const HybridSetup& s)
      : s_(s),
        plant_model_(plant_models::make_switched_plant(s.plant, s.friction, s.motor_friction)),
        loop_(s.loop),
        link_(s.link ? s.link(s) : direct_link(s)),
        recorder_(s.recording, metrics_setup(s)) {
    dac_.max = (1 << (s.dac.bits - 1)) - 1;  // the analog board's converter (5.7.14.2)
    dac_.scale = static_cast<float>(s.dac.full_scale);
    const auto states = plant_model_->state().size();
    B_ = plant_models::StateVector::Zero(states);
    B_(SwitchedPlant::kI) = plant_model_->current_input_gain();
    law_.a = plant_models::StateRow::Zero(states);
    law_.a(SwitchedPlant::kI) = -static_cast<double>(s.parameters.gains.k_i);  // s = w_1 - k_i i
    plant_model_->settle_friction(m_r_);
    result_ = result_for(s.plant, s.loop, s.setpoints, s.resistant_torque,
                         firmware::is_speed_control(s.parameters.structure));
  }

  SimulationResult run() {
    const auto wall_start = std::chrono::steady_clock::now();
    const double T_E = static_cast<double>(s_.parameters.T_E);
    long sample = 0;
    double next_sample = 0.0;
    ProgressReport progress(s_.progress);
    run_until_aborted(result_, [&] {
      record();
      while (t_ < s_.duration) {
        const double t_next =
            std::min({next_sample, dac_time_, loop_.next_edge(t_),
                      next_change(s_.resistant_torque, t_), trace_clock_.next(), s_.duration});
        advance_to(t_next);
        t_ = t_next;
        if (t_ >= s_.duration) {
          record_instant_if_due();
          break;
        }
        if (t_ == next_sample) {
          sense_and_step();
          ++sample;
          next_sample = static_cast<double>(sample) * T_E;
        }
        if (t_ >= dac_time_) {
          apply_dac();
        }
        on_time_event();
        record_instant_if_due();  // after the sample and the DAC of the same instant
        if (!s_.progress.empty()) {
          progress.update(t_, s_.duration);
        }
      }
    });
    result_.metrics = recorder_.finish(t_);
    result_.metrics.load_stick_slip_transitions = plant_model_->load_stick_slip_transitions();
    result_.metrics.wall_seconds = seconds_since(wall_start);
    return std::move(result_);
  }

 private:
  AffineDynamics plant_dynamics() const {
    AffineDynamics d = plant_model_->dynamics(0.0, m_r_);
    if (!bridge_on_) {
      d.A.row(SwitchedPlant::kI).setZero();  // bridge inhibited: no current flows
    }
    return d;
  }

  // The dynamics and events of the present configuration (bridge, friction structure,
  // comparator or sliding state, w_1, PWM level); rebuilt only when one of them changes.
  void refresh() {
    if (!dirty_) {
      return;
    }
    // The matrix changes with the bridge, the friction structure and sliding; a switching
    // of the bridge only changes g.
    const LoopConfiguration now{bridge_on_, plant_model_->structure(), loop_.sliding(), m_r_};
    const bool switching = now.powered && !now.sliding;  // the bridge at one of its levels
    bridge_u_ = switching ? loop_.u(plant_, B_, law_, plant_model_->state(), t_) : 0.0;
    if (!(now == configuration_) || rebuild_) {
      plant_ = plant_dynamics();
      powered_ = now.powered;
      closed_ = powered_ ? loop_.dynamics(plant_, B_, law_, t_) : plant_;
      propagator_.set_matrix(closed_.A);
      // u_eq's terms depend on the u = 0 dynamics only, not on w_1 or the bridge (1.15).
      ueq_row_.noalias() = law_.a * plant_.A;
      ueq_constant_ = law_.a.dot(plant_.g);
      ueq_gain_ = law_.a.dot(B_);
      configuration_ = now;
      rebuild_ = false;
      ++generation_;
    } else if (switching) {  // B = e_i / (r_a T_a): only di/dt moves
      closed_.g(SwitchedPlant::kI) =
          plant_.g(SwitchedPlant::kI) + B_(SwitchedPlant::kI) * bridge_u_;
    } else if (powered_) {
      closed_ = loop_.dynamics(plant_, B_, law_, t_);
    }
    EventList& list = event_lists_[loop_.comparator() > 0 ? 1 : 0];
    if (list.generation != generation_) {
      list.events.clear();
      if (powered_) {
        loop_.events(plant_, B_, law_, kLoopEvents, list.events);
      }
      plant_model_->friction_events(m_r_, kFrictionEvents, list.events);
      list.generation = generation_;
    }
    events_ = &list.events;
    dirty_ = false;
  }

  void advance_to(double t_end) {
    while (t_ < t_end) {
      rate_.count(t_);  // each pass is one event or one cached step
      refresh();
      // The series is summed for the span searched: up to t_end, or a little beyond the last
      // gap between events on this side (the next is likely there; if not, the next pass
      // searches twice as far).
      const int side = loop_.comparator() > 0 ? 1 : 0;
      const double span = std::min(t_end - t_, 1.05 * event_gap_[side]);
      using End = plant_models::ExactPropagator::Pass::End;
      const double i_before = plant_model_->state()(SwitchedPlant::kI);
      const auto pass = propagator_.advance(closed_.g, plant_model_->state(), span, *events_);
      if (s_.current_sense) {
        sensed_.add(i_before, plant_model_->state()(SwitchedPlant::kI), pass.t);
      }
      if (pass.end == End::Step) {  // a cached step: no event can occur in it
        t_ += pass.t;
        record();
        continue;
      }
      if (pass.end == End::Span) {
        event_gap_[side] *= 2.0;  // a gap too short to predict the next event grows back
        t_ = pass.t == t_end - t_ ? t_end : t_ + pass.t;
        if (!followed_by_time_event_row(t_end)) {
          record();
        }
        continue;
      }
      t_ += pass.t;
      event_gap_[side] = t_ - last_event_;
      last_event_ = t_;
      if (pass.id >= kFrictionEvents) {
        plant_model_->on_friction_event(pass.id - kFrictionEvents, m_r_);
        dirty_ = rebuild_ = true;
        refresh();
        loop_.on_law_change(plant_, B_, law_, plant_model_->state());
      } else {
        loop_.on_event(pass.id - kLoopEvents, plant_, B_, law_, plant_model_->state());
      }
      dirty_ = true;
      record();
    }
  }

  // Whether the row at the end of an interval without event can be left to the time event's
  // own row at the same instant: in hybrid-pwm every time event records one (the bridge
  // changes at the edges), with the same state, so a run that keeps no trace needs one of
  // the two for its metrics, not both (a third of a PWM run's rows). A trace keeps both.
  [[nodiscard]] bool followed_by_time_event_row(double t_end) const {
    return t_ == t_end && t_end < s_.duration && loop_.pwm_edges() && !recorder_.wants_signals();
  }

  // u_eq = -a (A x + g0) / (a B) (1.15), from terms kept by refresh().
  double u_eq_now() const {
    return -(ueq_row_.dot(plant_model_->state()) + ueq_constant_) / ueq_gain_;
  }

  void sense_and_step() {
    const plant_models::SensedMotion m = plant_model_->motion();
    SensorReadings in;
    in.motor_counts = encoder_counts(m.theta_M, s_.motor_encoder_phase);
    in.load_counts = encoder_counts(m.theta_L, s_.load_encoder_phase);
    in.n_M = static_cast<float>(m.n_M);
    in.n_L = static_cast<float>(m.n_L);
    if (s_.current_sense) {
      in.current_mean = sensed_.take(t_, plant_model_->state()(SwitchedPlant::kI));
      in.current_samples = 1;
    }
    controller_ = link_->step(t_, in);
    if (controller_.identification) {
      result_.identification.emplace_back(t_, *controller_.identification);
    }
    note_drive_state();
    const bool was_on = bridge_on_;
    bridge_on_ = controller_.bridge_enabled;
    if (was_on && !bridge_on_) {
      plant_model_->state()(SwitchedPlant::kI) = 0.0;  // no current through an inhibited bridge
    }
    if (bridge_on_ != was_on && s_.delay > 0.0) {
      // The bridge is enabled or inhibited now, the new w_1 comes after the delay: the row of
      // this transition (without a delay the DAC's row, at once, is it).
      dirty_ = true;
      record();
    }
    dac_.write_code(controller_.dac_code);
    pending_w1_ = static_cast<double>(dac_.value());
    dac_time_ = t_ + s_.delay;
    if (s_.delay == 0.0) {
      apply_dac();
    }
  }

  // The drive's state for the verdict: every newly latched fault with the time it was seen.
  void note_drive_state() {
    result_.final_state = controller_.state;
    const firmware::FaultCode fault = controller_.fault;
    if (fault != firmware::FaultCode::None &&
        (result_.faults.empty() || result_.faults.back().code != fault)) {
      result_.faults.push_back({t_, fault});
    }
  }

  // A wrapping 32-bit counter of N_cap counts per nominal displacement (5.16), `phase` counts
  // ahead.
  std::uint32_t encoder_counts(double theta, double phase) const {
    const double counts = std::floor(theta * s_.plant.N_cap + phase);
    return static_cast<std::uint32_t>(static_cast<std::int64_t>(counts));
  }

  void apply_dac() {
    dac_time_ = std::numeric_limits<double>::infinity();
    law_.b = pending_w1_;
    ++generation_;  // the loop's thresholds moved with w_1
    dirty_ = true;
    refresh();
    if (bridge_on_) {
      loop_.on_law_change(plant_, B_, law_, plant_model_->state());
    }
    dirty_ = true;
    record();
  }

  void on_time_event() {
    const double m_r = value_at(s_.resistant_torque, t_, 0.0);
    if (m_r != m_r_) {
      m_r_ = m_r;
      plant_model_->settle_friction(m_r_);
      dirty_ = rebuild_ = true;
      refresh();
      loop_.on_law_change(plant_, B_, law_, plant_model_->state());
    }
    // A digital loop's sample or decision; the row of a changed bridge level is a switching.
    const bool digital_switched = loop_.on_time(t_, law_, plant_model_->state());
    dirty_ = true;  // a PWM edge, a new w_1 or bridge state after the firmware step
    if (loop_.pwm_edges() || digital_switched) {
      record();
    }
  }

  // Each event's row goes to the metrics; the signals nobody reads (no trace streamed or
  // kept) are not computed: the metrics need the time, the current, the motion, s, sliding
  // and w_1.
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

  [[gnu::always_inline]] TraceRow make_row() {
    refresh();
    const plant_models::StateVector& x = plant_model_->state();
    const plant_models::SensedMotion m = plant_model_->motion();
    TraceRow r;
    r.t = t_;
    r.i = x(SwitchedPlant::kI);
    r.n = m.n_L;
    r.theta = m.theta_L;
    r.s = law_.at(x);
    r.w1 = law_.b;
    r.sliding = loop_.sliding();
    if (recorder_.wants_signals()) {
      fill_signals(r, m);
    } else {
      r.u = bridge_u_;  // for the switching count
    }
    return r;
  }

  // The rest of a trace row: the bridge, the torque and the controller's signals.
  void fill_signals(TraceRow& r, const plant_models::SensedMotion& m) const {
    r.m_t = plant_model_->transmitted_torque();
    r.n_M = m.n_M;
    r.theta_M = m.theta_M;
    r.load_stuck = plant_model_->load_stuck();
    r.u_eq = u_eq_now();
    r.u = powered_ && loop_.sliding() ? r.u_eq : bridge_u_;
    r.reference = controller_.reference;
    r.e_n = controller_.e_n;
    r.w_n = controller_.w_n;
    r.e_1 = controller_.e_1;
    r.x_R = controller_.x_R;
    r.speed_limited = controller_.speed_limited;
    r.current_limited = controller_.current_limited;
  }

  const HybridSetup& s_;
  std::unique_ptr<SwitchedPlant> plant_model_;
  HysteresisCurrentLoop loop_;
  std::unique_ptr<ControllerLink> link_;
  hal::host::CurrentReference dac_;  // the plant side of the DAC: code -> w_1
  ControllerOutputs controller_;     // of the last step
  bool bridge_on_ = false;
  plant_models::ExactPropagator propagator_;
  // The events of each comparator side, kept while the law, the structure (sliding
  // included) and the load torque stay: a switching of the bridge picks the other list.
  struct EventList {
    long generation = -1;
    std::vector<LinearEvent> events;
  };
  std::array<EventList, 2> event_lists_;
  long generation_ = 0;
  const std::vector<LinearEvent>* events_ = nullptr;  // of the present loop state
  struct LoopConfiguration {                          // what the matrix of the loop depends on
    bool powered = false;
    int stuck = 0;  // bodies held by stiction
    bool sliding = false;
    double m_r = 0.0;
    bool operator==(const LoopConfiguration&) const = default;
  };
  LoopConfiguration configuration_;
  bool rebuild_ = true;
  AffineDynamics plant_;   // u = 0 dynamics of the present configuration
  AffineDynamics closed_;  // with the bridge and the current loop
  bool powered_ = false;
  double bridge_u_ = 0.0;  // the bridge's voltage at its level; 0 unpowered or sliding
  bool dirty_ = true;
  plant_models::StateRow ueq_row_;
  double ueq_constant_ = 0.0;
  double ueq_gain_ = 1.0;
  plant_models::StateVector B_;
  SwitchingLaw law_;
  double t_ = 0.0;
  double last_event_ = 0.0;  // the time of the last state event
  // The last gap between two events, by the comparator's side during it (a rising current
  // and a falling one take different times).
  std::array<double, 2> event_gap_{std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::infinity()};
  double m_r_ = 0.0;
  double pending_w1_ = 0.0;
  double dac_time_ = std::numeric_limits<double>::infinity();
  // The board's current sense (HybridSetup::current_sense): the integral of i since the last
  // sample, by the trapezoid of each pass on the exact trajectory. Within a pass i is one
  // smooth piece of the loop's exponential, whose rule error h^3 |i''| / 12 (h the pass, i''
  // about i' / T_a) is largest on a current's rise: some 1e-4 of the mean over a T_E at a step
  // of w_1 on the bench, under the IdentificationCurrent frame's resolution (0.0002 per-unit).
  struct CurrentIntegral {
    double area = 0.0, since = 0.0;
    void add(double i0, double i1, double h) { area += 0.5 * (i0 + i1) * h; }
    // The mean since the last take (the present current when no time passed), restarted at t.
    double take(double t, double i_now) {
      const double span = t - since;
      const double mean = span > 0.0 ? area / span : i_now;
      area = 0.0;
      since = t;
      return mean;
    }
  } sensed_;
  RunRecorder recorder_;
  TraceClock trace_clock_{s_.recording.rate};
  SimulationResult result_;
  EventRateGuard rate_;
};

}  // namespace

parameters::AdcSettings adc_settings(const CurrentLoopSettings& loop,
                                     const firmware::ParameterSet& p) {
  const DigitalCurrentLoop& d = loop.digital;
  const double k_i = static_cast<double>(p.gains.k_i);
  return {d.adc_bits, d.adc_full_scale, d.adc_delay, d.sample_rate,
          static_cast<double>(p.i_max) + loop.delta_sh / k_i};
}

SimulationResult run_hybrid(const HybridSetup& setup) {
  return HybridRun(setup).run();
}

}  // namespace slimo::sil
