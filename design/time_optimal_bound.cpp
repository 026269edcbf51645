#include "design/time_optimal_bound.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "design/design_error.hpp"

namespace slimo::design {
namespace {

using State = Eigen::Vector3d;      // i, n, theta in the step's direction
using Generator = Eigen::Matrix4d;  // [A b; 0 0]: x' = A x + b for the state and a 1

// What each phase holds fixed.
enum class Held { Nothing, Current, Speed, Rest };

// The plant in the step's direction: the load torque and the friction opposing the motion.
struct Axis {
  double T_a, r_a, phi, u_max, T_m, T_theta, k_v;
  double load;     // m_r along the step: > 0 resists the move
  double coulomb;  // m_c, opposing the motion
  double i_max, n_max;
  // What the motor works against while moving.
  [[nodiscard]] double resistance() const { return load + coulomb; }
};

// x' = A x + b with the bridge at u, or with the current (or the speed) held (5.8-5.14).
Generator generator(const Axis& a, Held held, double u) {
  Generator M = Generator::Zero();
  M(2, 1) = 1.0 / a.T_theta;  // dtheta/dt = n / T_theta (5.14)
  if (held == Held::Speed) {
    return M;
  }
  if (held != Held::Rest) {
    M(1, 0) = a.phi / a.T_m;  // dn/dt = (phi i - m - k_v n) / T_m (5.13)
    M(1, 1) = -a.k_v / a.T_m;
    M(1, 3) = -a.resistance() / a.T_m;
  }
  if (held != Held::Current) {
    M(0, 0) = -1.0 / a.T_a;  // di/dt = (u - phi n - r_a i) / (r_a T_a) (5.8-5.12)
    M(0, 1) = -a.phi / (a.r_a * a.T_a);
    M(0, 3) = u / (a.r_a * a.T_a);
  }
  return M;
}

State propagate(const Generator& M, const State& x, double tau) {
  const Generator E = (M * tau).exp();
  return E.topLeftCorner<3, 3>() * x + E.topRightCorner<3, 1>();
}

// A phase ends when c x >= level (a limit reached) or at its time limit. A limit on one
// state variable puts it exactly on the limit (the bisection ends a hair past it, and a
// current's slope of 1 / (r_a T_a) would make that hair a current above its limit).
struct Event {
  Eigen::RowVector3d c;
  double level;
  int variable = -1;  // the state variable the limit is on; -1: a combination
  [[nodiscard]] double gap(const State& x) const { return c * x - level; }
  void snap(State& x) const {
    if (variable >= 0) {
      x(variable) = level / c(variable);
    }
  }
};

// The crossing of a continuous f from f(a) < 0 to f(b) >= 0 by the Illinois variant of false
// position: superlinear, and never leaving the bracket. Returns a point where f >= 0 within
// `tolerance` of the crossing (in t), or where |f| <= `small`.
template <typename F>
double crossing(double a, double fa, double b, double fb, const F& f, double tolerance,
                double small) {
  int kept = 0;  // which end stayed put last time: -1 a, +1 b
  for (int k = 0; k < 200 && b - a > tolerance; ++k) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > a && c < b)) {
      c = 0.5 * (a + b);
    }
    const double fc = f(c);
    if (fc >= 0.0) {
      b = c;
      fb = fc;
      if (kept == -1) {
        fa *= 0.5;  // a stayed twice: pull the next point toward it
      }
      kept = -1;
      if (fc <= small) {
        break;
      }
    } else {
      a = c;
      fa = fc;
      if (kept == 1) {
        fb *= 0.5;
      }
      kept = 1;
      if (-fc <= small) {
        b = c;  // on the crossing within `small`; its side is the caller's to settle
        break;
      }
    }
  }
  return b;
}

struct PhaseEnd {
  double tau = 0.0;
  int event = -1;  // which event ended it; -1: the time limit
};

// The first instant in (0, limit] at which an event fires: bracketed by doubling steps from
// the phase's time scale, then bisected (every event is monotone or unimodal within a phase,
// so the first bracket holds the first crossing). An event already true at the start fires
// at once.
template <std::size_t N>
PhaseEnd first_event(const Generator& M, const State& x0, double limit,
                     const std::array<Event, N>& events, double scale) {
  // The largest gap: continuous, >= 0 once any event has fired; the event it belongs to.
  const auto largest = [&](const State& x) {
    std::size_t k = 0;
    for (std::size_t j = 1; j < N; ++j) {
      k = events[j].gap(x) > events[k].gap(x) ? j : k;
    }
    return std::pair{events[k].gap(x), static_cast<int>(k)};
  };
  if constexpr (N == 0) {
    return {limit, -1};
  } else {
    if (const auto [g, k] = largest(x0); g >= 0.0) {
      return {0.0, k};
    }
    const auto gap = [&](double tau) { return largest(propagate(M, x0, tau)).first; };
    double lo = 0.0, g_lo = gap(0.0), hi = std::min(scale, limit), g_hi = gap(hi);
    for (int guard = 0; g_hi < 0.0; ++guard) {
      if (hi >= limit || guard > 200) {
        return {limit, -1};
      }
      lo = hi;
      g_lo = g_hi;
      hi = std::min(2.0 * hi, limit);
      g_hi = gap(hi);
    }
    const double tau = crossing(lo, g_lo, hi, g_hi, gap, 1e-13 * std::max(1.0, hi), 1e-13);
    return {tau, largest(propagate(M, x0, tau)).second};
  }
}

struct Move {
  double t = 0.0, theta = 0.0, peak_speed = 0.0;
};

// The bang-bang move with the reversal at t_s: where the axis stops, and when. With a profile
// it records the trajectory every dt.
class BangBang {
 public:
  explicit BangBang(const Axis& a) : a_(a) {}

  Move run(double t_s, std::vector<BoundSample>* profile = nullptr, double dt = 0.0) {
    profile_ = profile;
    dt_ = dt;
    t_ = 0.0;
    x_ = State(a_.load / a_.phi, 0.0, 0.0);  // at rest the drive holds the load torque
    peak_ = 0.0;
    record(x_);
    accelerate(t_s);
    brake();
    return {t_, x_(2), peak_};
  }

 private:
  void accelerate(double t_s) {
    const double u = a_.u_max;
    const Event breakaway{{a_.phi, 0.0, 0.0}, a_.resistance(), 0};  // phi i >= m: it moves
    const Event current_limit{{1.0, 0.0, 0.0}, a_.i_max, 0};
    const Event speed_limit{{0.0, 1.0, 0.0}, a_.n_max, 1};
    const Event voltage{{a_.r_a, a_.phi, 0.0}, a_.u_max};  // r_a i + phi n >= u_max
    if (phase(Held::Rest, u, t_s, std::array{breakaway}).event < 0) {
      return;
    }
    const PhaseEnd rise = phase(Held::Nothing, u, t_s, std::array{current_limit, speed_limit});
    if (rise.event == 0) {
      const PhaseEnd held = phase(Held::Current, 0.0, t_s, std::array{speed_limit, voltage});
      if (held.event == 1) {
        phase(Held::Nothing, u, t_s, std::array{speed_limit});
      }
    }
    if (x_(1) >= a_.n_max && t_ < t_s) {
      x_(0) = (a_.resistance() + a_.k_v * a_.n_max) / a_.phi;  // the current that holds n_max
      phase(Held::Speed, 0.0, t_s, std::array<Event, 0>{});
    }
  }

  void brake() {
    const Event current_limit{{-1.0, 0.0, 0.0}, a_.i_max, 0};  // i <= -i_max
    const Event stopped{{0.0, -1.0, 0.0}, 0.0, 1};             // n <= 0
    constexpr double kNever = 1e6;
    if (phase(Held::Nothing, -a_.u_max, kNever, std::array{stopped, current_limit}).event == 1) {
      phase(Held::Current, 0.0, kNever, std::array{stopped});
    }
  }

  template <std::size_t N>
  PhaseEnd phase(Held held, double u, double until, const std::array<Event, N>& events) {
    if (t_ >= until) {
      return {0.0, -1};
    }
    const Generator M = generator(a_, held, u);
    const double scale = held == Held::Nothing || held == Held::Rest ? 1e-2 * a_.T_a : 1e-3;
    const PhaseEnd end = first_event(M, x_, until - t_, events, scale);
    if (profile_ != nullptr && dt_ > 0.0) {
      for (double tau = next_sample() - t_; tau < end.tau; tau += dt_) {
        record(propagate(M, x_, tau), t_ + tau);
      }
    }
    x_ = propagate(M, x_, end.tau);
    if (end.event >= 0) {
      events[static_cast<std::size_t>(end.event)].snap(x_);
    }
    t_ += end.tau;
    peak_ = std::max(peak_, x_(1));
    record(x_);
    return end;
  }

  [[nodiscard]] double next_sample() const { return std::ceil(t_ / dt_ + 1e-9) * dt_; }

  void record(const State& x, double t = -1.0) {
    if (profile_ != nullptr) {
      profile_->push_back({t < 0.0 ? t_ : t, x(0), x(1), x(2)});
    }
    peak_ = std::max(peak_, x(1));
  }

  Axis a_;
  State x_ = State::Zero();
  double t_ = 0.0, peak_ = 0.0, dt_ = 0.0;
  std::vector<BoundSample>* profile_ = nullptr;
};

void require(bool ok, const std::string& why) {
  if (!ok) {
    throw DesignError("time-optimal bound: " + why);
  }
}

struct Problem {
  Axis axis;
  double distance;
};

Problem problem_of(const BoundRequest& r) {
  const auto& p = r.plant;
  require(std::isfinite(r.step) && r.step != 0.0,
          fmt::format("the step {} must be finite and not 0", r.step));
  require(std::isfinite(r.i_max) && r.i_max > 0.0, fmt::format("i_max = {} must be > 0", r.i_max));
  require(!r.n_max || (std::isfinite(*r.n_max) && *r.n_max > 0.0), "n_max must be > 0");
  require(std::isfinite(r.load_torque) && r.coulomb >= 0.0 && r.viscous >= 0.0,
          "the load torque must be finite and the friction >= 0");
  require(p.r_a * r.i_max < p.u_max,
          fmt::format("the bridge's u_max = {} cannot drive i_max = {} through r_a = {}", p.u_max,
                      r.i_max, p.r_a));
  const double direction = r.step > 0.0 ? 1.0 : -1.0;
  const double load = direction * r.load_torque;  // along the step: > 0 resists the move
  require(p.phi * r.i_max >= std::abs(r.load_torque),
          fmt::format("the load torque {} exceeds what the current limit {} holds at rest",
                      r.load_torque, r.i_max));
  require(p.phi * r.i_max > load + r.coulomb,
          fmt::format("the load torque {} and dry friction {} leave the current limit {} no "
                      "torque to accelerate with",
                      r.load_torque, r.coulomb, r.i_max));
  const double T_m = p.total_mechanical_time_constant();
  // Without a speed limit the bridge's voltage alone bounds the speed: n < u_max / phi.
  const double n_max = r.n_max.value_or(2.0 * p.u_max / p.phi);
  return {
      {p.T_a, p.r_a, p.phi, p.u_max, T_m, p.T_theta, r.viscous, load, r.coulomb, r.i_max, n_max},
      std::abs(r.step)};
}

// The reversal instant that stops the axis on the target: the stop position is continuous and
// non-decreasing in it, so a bracket and its bisection find it.
double reversal_instant(BangBang& move, double distance, double T_theta, double n_max) {
  double lo = 0.0, hi = std::max(distance * T_theta / n_max, 1e-4);
  for (int k = 0; move.run(hi).theta < distance; ++k) {
    require(k < 60, "the axis never covers the step (is the speed limit reachable?)");
    lo = hi;
    hi *= 2.0;
  }
  const auto short_of = [&](double t_s) { return move.run(t_s).theta - distance; };
  return crossing(lo, short_of(lo), hi, short_of(hi), short_of, 1e-12, 1e-12 * distance);
}

// The request's bang-bang move and the reversal instant that stops it on the target.
std::pair<BangBang, double> solve(const BoundRequest& r) {
  const Problem pb = problem_of(r);
  BangBang move(pb.axis);
  const double t_s = reversal_instant(move, pb.distance, pb.axis.T_theta, pb.axis.n_max);
  return {move, t_s};
}

}  // namespace

const char* bound_model(bool rigid_equivalent) {
  return rigid_equivalent ? "rigid equivalent (T_M + T_L)" : "rigid";
}

TimeOptimalBound time_optimal_bound(const BoundRequest& r) {
  auto [move, t_s] = solve(r);
  const Move m = move.run(t_s);
  return {m.t, t_s, m.peak_speed, r.plant.kind == plant_models::PlantKind::TwoMass};
}

std::vector<BoundSample> time_optimal_profile(const BoundRequest& r, double dt) {
  require(std::isfinite(dt) && dt > 0.0, "the profile's sampling period must be > 0");
  auto [move, t_s] = solve(r);
  std::vector<BoundSample> out;
  move.run(t_s, &out, dt);
  const double direction = r.step > 0.0 ? 1.0 : -1.0;
  for (auto& s : out) {
    s.i *= direction;
    s.n *= direction;
    s.theta *= direction;
  }
  return out;
}

}  // namespace slimo::design
