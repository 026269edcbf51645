#include "tests/peer/cvode_peer.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "tests/support/firmware_sets.hpp"

namespace slimo::testing::cvode_peer {

namespace {

// Where each quantity sits in CVODE's state vector, the current first. The rigid drive's
// motor is its load: one speed, one position.
struct Layout {
  int n_M, n_L, theta_M, theta_L, size;
};
constexpr int kI = 0;
constexpr Layout kRigid{1, 1, 2, 2, 3};    // i, n, theta (5.47-5.49)
constexpr Layout kTwoMass{1, 2, 3, 4, 5};  // i, n_M, n_L, theta_M, theta_L (6.46-6.50)

// The root functions of the present structure; only these are given to CVODE.
enum class Root { Comparator, LoadAtRest, BreakawayForward, BreakawayBackward };

void check(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("CVODE: ") + call + " returned " + std::to_string(flag));
  }
}

template <class T>
T* checked(T* created, const char* call) {
  if (created == nullptr) {
    throw std::runtime_error(std::string("CVODE: ") + call + " failed");
  }
  return created;
}

double value_at(const std::vector<sil::TimedValue>& steps, double t) {
  double v = 0.0;  // before the first step
  for (const auto& s : steps) {
    v = s.t <= t ? s.value : v;
  }
  return v;
}

double next_change(const std::vector<sil::TimedValue>& steps, double t) {
  double next = std::numeric_limits<double>::infinity();
  for (const auto& s : steps) {
    next = s.t > t ? std::min(next, s.t) : next;
  }
  return next;
}

// CVODE's objects, freed in the reverse order of their creation (also when the peer's
// constructor throws half-way).
struct Sundials {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver solver = nullptr;

  Sundials() = default;
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;
  ~Sundials() {
    CVodeFree(&mem);
    if (solver != nullptr) {
      SUNNonlinSolFree(solver);
    }
    if (y != nullptr) {
      N_VDestroy(y);
    }
    if (context != nullptr) {
      SUNContext_Free(&context);
    }
  }
};

class Peer {
 public:
  Peer(const sil::HybridSetup& s, const Tolerances& tol)
      : s_(s),
        p_(s.plant),
        L_(p_.kind == plant_models::PlantKind::TwoMass ? kTwoMass : kRigid),
        two_mass_(p_.kind == plant_models::PlantKind::TwoMass),
        alpha_t_(two_mass_ ? p_.alpha_t() : 0.0),
        T_load_(two_mass_ ? p_.T_L : p_.T_m),
        k_i_(static_cast<double>(s.parameters.gains.k_i)),
        dac_max_((1 << (s.dac.bits - 1)) - 1),
        link_(sil::direct_link(s)) {
    if (s.loop.kind != sil::CurrentLoopKind::Real) {
      throw std::invalid_argument("the CVODE peer simulates the hybrid-real loop only");
    }
    if (two_mass_ && (s.motor_friction.dry() || s.motor_friction.viscous != 0.0)) {
      throw std::invalid_argument("the CVODE peer has friction on the load only");
    }
    check(SUNContext_Create(nullptr, &cv_.context), "SUNContext_Create");
    cv_.y = checked(N_VNew_Serial(L_.size, cv_.context), "N_VNew_Serial");
    N_VConst(0.0, cv_.y);
    // Not stiff (the fastest mode, the two-mass screw, is ~400 rad/s): Adams.
    cv_.mem = checked(CVodeCreate(CV_ADAMS, cv_.context), "CVodeCreate");
    check(CVodeInit(cv_.mem, &Peer::rhs, 0.0, cv_.y), "CVodeInit");
    check(CVodeSetUserData(cv_.mem, this), "CVodeSetUserData");
    check(CVodeSStolerances(cv_.mem, tol.rtol, tol.atol), "CVodeSStolerances");
    // Functional iteration: no Jacobian, no linear solver, the right choice for Adams.
    cv_.solver = checked(SUNNonlinSol_FixedPoint(cv_.y, 0, cv_.context), "SUNNonlinSol_FixedPoint");
    check(CVodeSetNonlinearSolver(cv_.mem, cv_.solver), "CVodeSetNonlinearSolver");
    m_r_ = value_at(s.resistant_torque, 0.0);
    settle(y());
    result_.load_stick_slip_transitions = 0;  // counted from the structure at the start
  }

  Result run() {
    const double T_E = static_cast<double>(s_.parameters.T_E);
    result_.samples.reserve(static_cast<std::size_t>(s_.duration / T_E) + 2);
    long sample = 0;
    double next_sample = 0.0;
    double t = 0.0;
    while (t < s_.duration) {
      if (t == next_sample) {
        sense_and_step(t);
        next_sample = static_cast<double>(++sample) * T_E;
      }
      if (t >= dac_time_) {
        apply_dac();
      }
      if (const double m_r = value_at(s_.resistant_torque, t); m_r != m_r_) {
        m_r_ = m_r;
        settle(y());  // a stuck load may break loose
      }
      note_bridge_voltage(t);
      t = integrate(
          t, std::min({next_sample, dac_time_, next_change(s_.resistant_torque, t), s_.duration}));
    }
    count_steps();
    result_.sim_seconds = t;
    return std::move(result_);
  }

 private:
  double* y() { return N_VGetArrayPointer(cv_.y); }

  // m_t = k_t (theta_M - theta_L) + alpha_t (n_M - n_L) (6.48f).
  double transmitted_torque(const double* y) const {
    return p_.k_t * (y[L_.theta_M] - y[L_.theta_L]) + alpha_t_ * (y[L_.n_M] - y[L_.n_L]);
  }

  // The torque driving the load apart from its own friction: m_t - m_r (6.47), or
  // phi i - m_r for the rigid drive (5.48).
  double driving_torque(const double* y) const {
    return (two_mass_ ? transmitted_torque(y) : p_.phi * y[kI]) - m_r_;
  }

  double bridge_voltage() const {
    if (!bridge_on_) {
      return 0.0;
    }
    return comparator_ > 0 ? s_.loop.u_max : s_.loop.u_min;
  }

  void derivatives(const double* y, double* dy) const {
    // (5.47, 6.50); an inhibited bridge lets no current flow.
    dy[kI] = bridge_on_ ? -y[kI] / p_.T_a - p_.phi * y[L_.n_M] / (p_.r_a * p_.T_a) +
                              bridge_voltage() / (p_.r_a * p_.T_a)
                        : 0.0;
    if (two_mass_) {
      dy[L_.n_M] = (p_.phi * y[kI] - transmitted_torque(y)) / p_.T_M;  // (6.48b, 6.49)
      dy[L_.theta_M] = y[L_.n_M] / p_.T_theta;                         // (6.48d)
    }
    // (5.48, 6.48c) with the friction of 6.9; a stuck load stays at n_L = 0 (6.82).
    const double friction = f().viscous * y[L_.n_L] + f().coulomb * slip_sign_;
    dy[L_.n_L] = stuck_ ? 0.0 : (driving_torque(y) - friction) / T_load_;
    dy[L_.theta_L] = y[L_.n_L] / p_.T_theta;  // (5.49, 6.48e)
  }

  // s = w_1 - k_i i (5.6's switching law of the hybrid current loop).
  double switching_law(const double* y) const { return w1_ - k_i_ * y[kI]; }

  double root(Root r, const double* y) const {
    switch (r) {
      case Root::Comparator:  // s leaves the band on the far side (5.6)
        return switching_law(y) + (comparator_ > 0 ? s_.loop.delta_sh : -s_.loop.delta_sh);
      case Root::LoadAtRest:
        return y[L_.n_L];
      case Root::BreakawayForward:
        return driving_torque(y) - f().stiction;
      case Root::BreakawayBackward:
        return driving_torque(y) + f().stiction;
    }
    return 1.0;
  }

  static int rhs(sunrealtype /*t*/, N_Vector y, N_Vector dy, void* self) {
    auto& peer = *static_cast<Peer*>(self);
    ++peer.result_.rhs_evaluations;
    peer.derivatives(N_VGetArrayPointer(y), N_VGetArrayPointer(dy));
    return 0;
  }

  static int roots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* self) {
    const auto& peer = *static_cast<const Peer*>(self);
    for (int k = 0; k < peer.root_count_; ++k) {
      g[k] = peer.root(peer.active_[static_cast<std::size_t>(k)], N_VGetArrayPointer(y));
    }
    return 0;
  }

  const plant_models::Friction& f() const { return s_.friction; }

  // Decides the load's friction structure at rest or moving (6.9): slipping while n_L != 0;
  // at n_L = 0 held while |driving torque| <= m_s, else breaking loose in its direction.
  void settle(double* y) {
    if (!f().dry()) {
      set_structure(false, 0.0);
    } else if (y[L_.n_L] != 0.0) {
      set_structure(false, y[L_.n_L] > 0.0 ? 1.0 : -1.0);
    } else if (const double net = driving_torque(y); std::abs(net) <= f().stiction) {
      set_structure(true, 0.0);
    } else {
      set_structure(false, net > 0.0 ? 1.0 : -1.0);
    }
  }

  void set_structure(bool stuck, double slip_sign) {
    result_.load_stick_slip_transitions += stuck != stuck_ ? 1 : 0;
    stuck_ = stuck;
    slip_sign_ = slip_sign;
  }

  void on_root(Root r, double* y) {
    switch (r) {
      case Root::Comparator:
        comparator_ = -comparator_;
        break;
      case Root::LoadAtRest:
        y[L_.n_L] = 0.0;  // exactly at rest: it sticks or reverses
        settle(y);
        break;
      case Root::BreakawayForward:  // located at |net| = m_s: it moves off
        set_structure(false, 1.0);
        break;
      case Root::BreakawayBackward:
        set_structure(false, -1.0);
        break;
    }
  }

  // The encoder: a wrapping 32-bit counter of floor(theta N_cap) (5.16).
  std::uint32_t encoder(double theta) const {
    return static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(theta * p_.N_cap)));
  }

  void sense_and_step(double t) {
    const double* x = y();
    sil::SensorReadings in;
    in.motor_counts = encoder(x[L_.theta_M]);
    in.load_counts = encoder(x[L_.theta_L]);
    in.n_M = static_cast<float>(x[L_.n_M]);
    in.n_L = static_cast<float>(x[L_.n_L]);
    result_.samples.push_back({t, x[L_.theta_L], in.load_counts});
    const sil::ControllerOutputs out = link_->step(t, in);
    bridge_on_ = out.bridge_enabled;
    if (!bridge_on_) {
      y()[kI] = 0.0;  // an inhibited bridge: no current from this instant on
    }
    // The signed DAC of the analog board, in the converter's float arithmetic (5.7.14.2).
    const std::int32_t code = std::clamp(out.dac_code, -dac_max_, dac_max_);
    pending_w1_ =
        static_cast<double>(static_cast<float>(code) * static_cast<float>(s_.dac.full_scale) /
                            static_cast<float>(dac_max_));
    dac_time_ = t + s_.delay;
  }

  void apply_dac() {
    w1_ = pending_w1_;
    dac_time_ = std::numeric_limits<double>::infinity();
    if (!bridge_on_) {
      return;
    }
    const double s = switching_law(y());  // the comparator sees the new w_1 at once (5.6)
    comparator_ = s >= s_.loop.delta_sh ? +1 : s <= -s_.loop.delta_sh ? -1 : comparator_;
  }

  void note_bridge_voltage(double t) {
    const double u = bridge_voltage();
    if (u != last_u_) {
      result_.switching_times.push_back(t);
      last_u_ = u;
    }
  }

  // CVODE counts the steps since the last (re)initialisation.
  void count_steps() {
    long steps = 0;
    check(CVodeGetNumSteps(cv_.mem, &steps), "CVodeGetNumSteps");
    result_.steps += steps;
  }

  // Restarts CVODE at t from the present state with the root functions of the present
  // structure, each in its active direction.
  void restart(double t, double t_stop) {
    count_steps();
    check(CVodeReInit(cv_.mem, t, cv_.y), "CVodeReInit");
    ++result_.reinitialisations;
    root_count_ = 0;
    std::array<int, 3> direction{};
    const auto add = [&](Root r, int dir) {
      active_[static_cast<std::size_t>(root_count_)] = r;
      direction[static_cast<std::size_t>(root_count_++)] = dir;
    };
    if (bridge_on_) {
      add(Root::Comparator, comparator_ > 0 ? -1 : +1);
    }
    if (f().dry() && stuck_) {
      add(Root::BreakawayForward, +1);
      add(Root::BreakawayBackward, -1);
    } else if (f().dry()) {
      add(Root::LoadAtRest, slip_sign_ > 0.0 ? -1 : +1);
    }
    check(CVodeRootInit(cv_.mem, root_count_, root_count_ > 0 ? &Peer::roots : nullptr),
          "CVodeRootInit");
    if (root_count_ > 0) {
      check(CVodeSetRootDirection(cv_.mem, direction.data()), "CVodeSetRootDirection");
    }
    check(CVodeSetStopTime(cv_.mem, t_stop), "CVodeSetStopTime");
  }

  // Integrates from t to t_stop, handling every root on the way; returns t_stop.
  double integrate(double t, double t_stop) {
    restart(t, t_stop);
    for (;;) {
      const int flag = CVode(cv_.mem, t_stop, cv_.y, &t, CV_NORMAL);
      check(flag, "CVode");
      if (flag != CV_ROOT_RETURN) {
        return t_stop;
      }
      std::array<int, 3> found{};
      check(CVodeGetRootInfo(cv_.mem, found.data()), "CVodeGetRootInfo");
      for (int k = 0; k < root_count_; ++k) {
        if (found[static_cast<std::size_t>(k)] != 0) {
          on_root(active_[static_cast<std::size_t>(k)], y());
        }
      }
      note_bridge_voltage(t);
      restart(t, t_stop);
    }
  }

  const sil::HybridSetup& s_;
  const plant_models::PlantParameters& p_;
  Layout L_;
  bool two_mass_;
  double alpha_t_, T_load_, k_i_;
  std::int32_t dac_max_;
  std::unique_ptr<sil::ControllerLink> link_;

  Sundials cv_;
  std::array<Root, 3> active_{};
  int root_count_ = 0;

  bool bridge_on_ = false;
  int comparator_ = +1;  // +1: u_max, -1: u_min
  double last_u_ = 0.0;
  double w1_ = 0.0, pending_w1_ = 0.0;
  double dac_time_ = std::numeric_limits<double>::infinity();
  double m_r_ = 0.0;
  bool stuck_ = false;
  double slip_sign_ = 0.0;
  Result result_;
};

}  // namespace

Result run(const sil::HybridSetup& setup, const Tolerances& tolerances) {
  return Peer(setup, tolerances).run();
}

sil::HybridSetup bench_move() {
  auto spec = bench_spec();
  spec.speed_limit = design::SpeedLimitMode::Segments;
  sil::HybridSetup setup;
  setup.plant = *plant_models::preset("rigid");
  setup.parameters = firmware_set(spec);
  setup.setpoints = {{0.0, 25.0}};
  setup.loop.kind = sil::CurrentLoopKind::Real;
  setup.duration = 0.8;
  return setup;
}

sil::HybridSetup two_mass_with_friction() {
  sil::HybridSetup setup;
  setup.plant = *plant_models::preset("two-mass");
  setup.parameters = firmware_set(two_mass_partial_spec());
  setup.friction = {0.0, 0.08, 0.1};
  setup.setpoints = {{0.0, 0.05}};
  setup.loop.kind = sil::CurrentLoopKind::Real;
  setup.duration = 1.0;
  return setup;
}

}  // namespace slimo::testing::cvode_peer
