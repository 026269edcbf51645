#include "cli/commission_command.hpp"
#include "cli/command_errors.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "can/bus_factory.hpp"
#include "cli/design_options.hpp"
#include "cli/drive_step.hpp"
#include "cli/identification_run.hpp"
#include "cli/numbers.hpp"
#include "cli/plant_options.hpp"
#include "cli/sil_command.hpp"
#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"
#include "design/design_error.hpp"
#include "design/design_units.hpp"
#include "design/polynomial.hpp"
#include "io/output_file.hpp"
#include "io/output_paths.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"
#include "sil/metrics.hpp"
#include "sil/output_units.hpp"
#include "sil/run_bounds.hpp"

namespace slimo::cli {

namespace {

using identification::RigidIdentification;

// The checks of the verification step against its prediction, and of the design on the
// identified plant against the one on the true axis (issue 17): a pole within 5 %, the
// overshoot within 1 percentage point, the rise time within 10 %.
constexpr double kPoleTolerance = 0.05;
constexpr double kOvershootTolerancePp = 1.0;
constexpr double kRiseTolerance = 0.10;
// s added to a two-mass axis' step beyond slimo sil's default duration (travel and 0.5 s):
// its partial design rings for longer (settling measured up to 1.2 s on the thesis' bench).
constexpr double kTwoMassRinging = 1.5;

struct CommissionOptions {
  IdentifyOptions axis;
  std::optional<double> step;  // the verification step; default: verification_step()
  std::string params_out;
};

// A design by the thesis' rules. A rigid axis: the position controller with integrator (5.5),
// the poles by the default rule (design/default_poles.hpp: the thesis' poles scaled so that
// the largest fed-back gain takes the bench's share of its quantization maximum, 5.4.6), the
// speed limit in the bench's six segments (5.6.8, 5.7.15) when they fit the plant, else a
// fixed limit. A two-mass axis: the partial structure (6.12) by the rule of 6.12.2 below, or
// the complete one (6.10) where the partial cannot serve it.
struct Design {
  design::DesignResult result;
  design::Limits limits;
  std::string speed_limit;
  parameters::ParameterFile set;
  std::string poles_chosen;  // how, in words
};

Design design_with(const parameters::DesignFields& d, const plant_models::PlantParameters& plant) {
  Design out;
  const design::DesignRequest request = design_request(d, plant);
  out.limits = design_limits(d, request);
  out.result = design::design_controller(request);
  out.speed_limit = d.speed_limit.value_or("");
  out.set = parameters::from_design(
      out.result, design::analyse(out.result, out.limits, std::nullopt), out.limits);
  out.poles_chosen = out.result.request.pole_choice.reason;
  return out;
}

Design rigid_design(const plant_models::PlantParameters& plant) {
  for (const char* speed_limit : {"segments:6", "fixed"}) {
    parameters::DesignFields d = design_defaults();
    d.speed_limit = speed_limit;
    try {
      return design_with(d, plant);
    } catch (const design::DesignError&) {
      if (std::string_view(speed_limit) == "fixed") {
        throw;
      }
    }
  }
  throw design::DesignError("no design");  // not reached: the fixed limit rethrows
}

// How much slower than the imposed poles' real part -rho the slowest pole the design did not
// impose (nor the speed measurement's -2/T_E) decays, relative to rho: negative when every
// one is faster. The closed-loop poles less the one nearest each imposed pole and the
// measurement's.
double lag(const design::DesignResult& r, double rho) {
  design::Roots others = r.closed_loop_poles;
  design::Roots taken = r.request.poles;
  taken.emplace_back(-2.0 / r.request.T_E, 0.0);
  for (const auto& p : taken) {
    if (others.empty()) {
      break;
    }
    others.erase(std::min_element(others.begin(), others.end(), [&](auto a, auto b) {
      return std::abs(a - p) < std::abs(b - p);
    }));
  }
  double slowest = -std::numeric_limits<double>::infinity();
  for (const auto& p : others) {
    slowest = std::max(slowest, (p.real() + rho) / rho);
  }
  return slowest;
}

// The closed-loop poles of `gains` on `plant` (the sampled loop that runs, s = ln z / T_E).
design::Roots poles_on(const Design& d, const plant_models::PlantParameters& plant) {
  const design::SampledLoop loop =
      design::sampled_loop(d.result.request.structure, plant, d.result.speed_model,
                           d.result.request.T_E, d.result.gains);
  return design::to_continuous(design::eigenvalues(loop.closed_loop()), d.result.request.T_E);
}

// Each pole of `reference` against the nearest one of `designed` not yet taken: the largest
// relative distance.
double largest_pole_error(design::Roots designed, const design::Roots& reference) {
  double worst = 0.0;
  for (const auto& p : reference) {
    if (designed.empty()) {  // not the same loop: no pole to compare with
      return std::numeric_limits<double>::infinity();
    }
    const auto nearest = std::min_element(designed.begin(), designed.end(), [&](auto a, auto b) {
      return std::abs(a - p) < std::abs(b - p);
    });
    worst = std::max(worst, std::abs(*nearest - p) / std::abs(p));
    designed.erase(nearest);
  }
  return worst;
}

// How far the identification's intervals leave the design's closed-loop poles: each pole's
// largest shift, relative to it, when one identified parameter is at an end of its 95 %
// interval (the design's gains held): T_m of a rigid axis; k_t, T_M, or T_L with T_M + T_L
// held, of a two-mass axis. One parameter at a time: the intervals are each parameter's.
// An identified parameter's 95 % half-width in `confidence`: 0 when it is not there (not
// identified: known), none when it is there but not a finite number (undetermined).
std::optional<double> half_width_of(const nlohmann::json& confidence, const std::string& name) {
  const auto width = confidence.find(name);
  if (width == confidence.end()) {
    return 0.0;
  }
  if (width->is_number() && std::isfinite(width->get<double>())) {
    return width->get<double>();
  }
  return std::nullopt;
}

struct PoleUncertainty {
  double largest_shift = 0.0;
  std::string by;  // the parameter that moves them most
};

PoleUncertainty pole_uncertainty(const Design& d, const plant_models::PlantParameters& plant,
                                 const nlohmann::json& confidence) {
  PoleUncertainty out;
  const bool two_mass = plant.kind == plant_models::PlantKind::TwoMass;
  for (const char* name :
       two_mass ? std::vector<const char*>{"k_t", "T_M", "T_L"} : std::vector<const char*>{"T_m"}) {
    const std::optional<double> width = half_width_of(confidence, name);
    if (!width) {
      return {std::numeric_limits<double>::infinity(), name};
    }
    const double half_width = *width;
    for (const double sign : {-1.0, 1.0}) {
      plant_models::PlantParameters off = plant;
      const std::string_view n = name;
      if (n == "k_t") {
        off.k_t += sign * half_width;
      } else if (n == "T_M") {
        off.T_M += sign * half_width;
      } else if (n == "T_L") {  // the rigid body's inertia is what the experiment knows best
        off.T_L += sign * half_width;
        off.T_M -= sign * half_width;
      } else {
        off.T_m += sign * half_width;
      }
      if (!(off.k_t > 0.0 && off.T_M > 0.0 && off.T_L > 0.0 && off.T_m > 0.0)) {
        return {std::numeric_limits<double>::infinity(), name};  // an interval reaching 0
      }
      double shift = largest_pole_error(poles_on(d, off), d.result.sampled_closed_loop_poles);
      if (std::isnan(shift)) {
        shift = std::numeric_limits<double>::infinity();
      }
      if (shift > out.largest_shift) {
        out = {shift, name};
      }
    }
  }
  return out;
}

bool stable(const design::DesignResult& r) {
  return std::all_of(r.sampled_closed_loop_poles.begin(), r.sampled_closed_loop_poles.end(),
                     [](const auto& p) { return p.real() < 0.0; });
}

// A stable partial design at one rho: how much slower than -rho its computed poles are (lag),
// its fed-back gain nearest (or furthest beyond) its quantization maximum (6.96), as a share
// of that maximum, and how far the identification's intervals leave its poles.
struct AlignedCandidate {
  Design design;
  double rho = 0.0;
  double lag = 0.0;
  design::QuantizationMaximum largest;
  PoleUncertainty uncertain;
  [[nodiscard]] double share() const { return std::abs(largest.value) / largest.maximum; }
  // The thesis' conditions: within the maxima, no computed pole slower than -rho (to kAligned).
  [[nodiscard]] bool aligned() const { return lag <= kAligned; }
  [[nodiscard]] bool fits() const { return aligned() && share() <= 1.0; }
  // And the poles known: the intervals move none of them by more than `shift`.
  [[nodiscard]] bool acceptable(double shift) const {
    return fits() && uncertain.largest_shift <= shift;
  }
  static constexpr double kAligned = 0.01;
};

// The two-mass structures commissioning designs: the partial (6.12), the complete (6.10)
// where the partial cannot keep its gains within their maxima, and the load side's alone
// (6.14) where neither can. The first two by the pattern of fig. 6.5 at -rho: the partial
// imposes four poles, -rho +- j rho/2 and -rho +- j rho (6.12.2), the complete also the real
// -rho (6.10.5: -148, -148 +- j74, -148 +- j148 on the bench); the load side's three, -rho and
// -rho +- j rho (6.105), its oscillating pair computed.
enum class TwoMassStructure { Partial, Complete, Load };

struct StructureRule {
  const char* name;      // as --structure names it
  const char* section;   // the thesis' rule
  const char* imposed;   // the poles it imposes, in words
  const char* fallback;  // why it was taken, after those before it
};

StructureRule rule_of(TwoMassStructure s) {
  switch (s) {
    case TwoMassStructure::Partial:
      return {"two-mass-partial", "6.12.2", "four poles aligned, -rho +- j rho/2 and -rho +- j rho",
              ""};
    case TwoMassStructure::Complete:
      return {"two-mass-complete", "6.10.5",
              "five poles aligned, -rho, -rho +- j rho/2 and -rho +- j rho",
              "; the complete structure (6.10): no partial design (6.12.2) keeps its gains within "
              "their maxima on this axis"};
    case TwoMassStructure::Load:
      break;
  }
  return {"two-mass-load", "6.14.2", "three poles aligned, -rho and -rho +- j rho (6.105)",
          "; the load side's alone (6.14): neither a partial (6.12.2) nor a complete design "
          "(6.10.5) fits on this axis; its oscillating poles as damped as the others, for a "
          "quasi-rigid response (6.14.2)"};
}

std::string imposed_poles(TwoMassStructure s, double rho) {
  if (s == TwoMassStructure::Load) {
    return fmt::format("-{0:.9g},-{0:.9g}+{0:.9g}j", rho);
  }
  return fmt::format("{2}-{0:.9g}+{1:.9g}j,-{0:.9g}+{0:.9g}j", rho, 0.5 * rho,
                     s == TwoMassStructure::Partial ? std::string() : fmt::format("-{:.9g},", rho));
}

// The design of `structure` at rho (its imposed poles, K_w zi:-rho, a fixed speed limit), if
// there is one and it is stable; its poles' uncertainty under the identification's
// `confidence` (none: known exactly).
std::optional<AlignedCandidate> aligned_design(const plant_models::PlantParameters& plant,
                                               TwoMassStructure structure, double rho,
                                               const nlohmann::json& confidence) {
  parameters::DesignFields d = design_defaults();
  d.speed_limit = "fixed";
  d.structure = rule_of(structure).name;
  d.poles = imposed_poles(structure, rho);
  d.kw = fmt::format("zi:-{:.9g}", rho);
  try {
    AlignedCandidate c{design_with(d, plant), rho, 0.0, {}, {}};
    if (!stable(c.design.result)) {
      return std::nullopt;
    }
    c.lag = lag(c.design.result, rho);
    for (const auto& q : design::quantization_maxima(c.design.result)) {
      if (c.largest.maximum == 0.0 || std::abs(q.value) / q.maximum > c.share()) {
        c.largest = q;
      }
    }
    c.uncertain = pole_uncertainty(c.design, plant, confidence);
    return c;
  } catch (const design::DesignError&) {  // no such design at this rho
    return std::nullopt;
  }
}

// rho searched from 10 to 600 rad/s in steps of 2 %.
constexpr double kLowestRho = 10.0, kHighestRho = 600.0, kRhoStep = 1.02;

// A structure's designs over the rho searched: those that fit the thesis' conditions (rising
// rho), and the aligned stable one nearest its maxima (for a refusal).
struct RhoScan {
  std::vector<AlignedCandidate> fitting;
  std::optional<AlignedCandidate> closest;
};

RhoScan scan_rho(const plant_models::PlantParameters& plant, TwoMassStructure structure,
                 const nlohmann::json& confidence) {
  RhoScan out;
  for (double rho = kLowestRho; rho <= kHighestRho; rho *= kRhoStep) {
    auto found = aligned_design(plant, structure, rho, confidence);
    if (found && found->aligned() && (!out.closest || found->share() < out.closest->share())) {
      out.closest = *found;
    }
    if (found && found->fits()) {
      out.fitting.push_back(std::move(*found));
    }
  }
  return out;
}

// The refusal of an axis neither structure designs within the maxima, naming the partial
// structure's closest design.
design::DesignError no_two_mass_design(const RhoScan& partial) {
  const auto& closest = partial.closest;
  return design::DesignError(fmt::format(
      "no partial two-mass design (6.12.2) with poles aligned at -rho, rho {}-{} rad/s, is "
      "stable with every gain within its quantization maximum (6.96) on this axis{}, nor a "
      "complete one (6.10.5), nor one on the load side alone (6.14.2) with its oscillating "
      "poles as damped as the others: design it by hand (slimo design --plant PLANT.toml "
      "--poles ...), or raise the maxima (a finer encoder, a longer T_E)",
      kLowestRho, kHighestRho,
      closest ? fmt::format(" (the closest, rho = {:.4g} rad/s, needs {} = {:.4g}, {:.3g} times "
                            "its maximum {:.4g})",
                            closest->rho, closest->largest.gain, closest->largest.value,
                            closest->share(), closest->largest.maximum)
              : std::string(" (none is stable with its computed poles aligned)")));
}

// The thesis' rule for the partial two-mass structure (6.12.2): four poles aligned as fig.
// 6.5, -rho +- j rho/2 and -rho +- j rho, the other three computed, rho such that they are
// aligned with the four (the bench: rho = 148, the remaining pair -147 +- j233), every gain
// within its quantization maximum (6.96), the loop stable, K_w cancelling a pole at -rho
// (zi:-rho), a fixed speed limit. Made well-posed: rho is the largest at which no computed
// pole is slower than -rho (1 % allowed), so that the slowest pole of the loop decays as fast
// as the rule can make it; where it is reached a computed pole aligns, or a gain reaches its
// maximum. (The nearest computed pole's alignment alone has several solutions on many axes,
// among them designs with a pole near 0, and the choice jumps between them with the plant.)
// And made robust (the thesis' own caveat, 6.11.1: the design holds only if the parameters
// are known well enough): rho is also no larger than the identification's intervals allow,
// none of them moving a pole by more than 3 %. Where the computed poles align the loop is
// fragile (on random axes a 0.5 % error of T_M moves a pole 50-130 % there, 4 % at half that
// rho), so the known plant, not the maxima, usually sets rho.
// The last acceptable step of the scan is refined by bisection. Should no rho keep the poles
// within 3 % (a parameter the experiment determines poorly: the thesis' bench, T_L / T_M =
// 0.05, leaves T_L +-13 %), the largest rho that leaves them at most 10 % more uncertain than
// the least uncertain rho (a flat minimum: the fastest of the nearly equal), and the report
// warns above 5 %. Where no partial design fits the maxima at any rho (a heavy motor: K_nM
// beyond its maximum at every rho, the computed poles fast), the complete structure (6.10),
// every pole imposed, by the same rule; where neither does, the load side's alone (6.14), its
// three poles imposed (6.105) and its oscillating pair no slower than -rho (the quasi-rigid
// response of 6.14.2); where none does, the refusal names the partial design that comes
// closest to the maxima. `only`: that structure alone (the true axis' reference design).
Design two_mass_design(const plant_models::PlantParameters& plant, const nlohmann::json& confidence,
                       std::optional<TwoMassStructure> only) {
  constexpr int kBisections = 14;  // 2 % / 2^14: rho to about 1e-6
  constexpr double kNearlyLeast = 1.1;
  // Within 3 %, a margin under the 5 % compared: the intervals are taken one at a time, and a
  // fit's errors combine (on 38 random axes, at 5 %: 3 missed by 5.1-8.4 % unwarned; at 3 %:
  // 2, by 5.1-5.3 %).
  constexpr double kKnownShift = 0.03;
  std::optional<RhoScan> partial;
  TwoMassStructure structure = TwoMassStructure::Partial;
  RhoScan scan;
  for (const TwoMassStructure s :
       {TwoMassStructure::Partial, TwoMassStructure::Complete, TwoMassStructure::Load}) {
    if (only && s != *only) {
      continue;
    }
    structure = s;
    scan = scan_rho(plant, s, confidence);
    if (!scan.fitting.empty()) {
      break;
    }
    if (s == TwoMassStructure::Partial) {
      partial = scan;
    }
  }
  if (scan.fitting.empty()) {
    if (!partial) {
      throw design::DesignError(fmt::format("no {} design ({}) on this axis",
                                            rule_of(structure).name, rule_of(structure).section));
    }
    throw no_two_mass_design(*partial);
  }
  double least = std::numeric_limits<double>::infinity();
  for (const auto& c : scan.fitting) {
    least = std::min(least, c.uncertain.largest_shift);
  }
  const bool known = least <= kKnownShift;
  const double allowed = known ? kKnownShift : kNearlyLeast * least;
  const auto last = std::find_if(scan.fitting.rbegin(), scan.fitting.rend(),
                                 [&](const auto& c) { return c.acceptable(allowed); });
  AlignedCandidate best = *last;
  double above = best.rho * kRhoStep;  // the coarse rho after the best: not acceptable
  for (int k = 0; k < kBisections && above <= kHighestRho; ++k) {
    const double rho = 0.5 * (best.rho + above);
    if (auto found = aligned_design(plant, structure, rho, confidence);
        found && found->acceptable(allowed)) {
      best = std::move(*found);
    } else {
      above = rho;
    }
  }
  const StructureRule rule = rule_of(structure);
  best.design.poles_chosen = fmt::format(
      "rho = {:.5g} rad/s ({}): {}, {}, no computed pole slower than -rho (1 % allowed; the "
      "slowest at Re = -{:.3g} rho), every gain within its quantization maximum (6.96){}",
      best.rho, rule.section, rule.imposed,
      known ? std::string("the largest rho at which the identification's intervals move no pole "
                          "by more than 3 %")
            : fmt::format("the largest rho at which the identification's intervals move the "
                          "poles by no more than 1.1 times the least they can ({:.3g} %; none "
                          "keeps them within 3 %)",
                          100.0 * least),
      1.0 - best.lag, rule.fallback);
  return std::move(best.design);
}

// The two-mass structure a design has.
TwoMassStructure two_mass_structure_of(const Design& d) {
  switch (d.result.gains.structure) {
    case design::Structure::TwoMassComplete:
      return TwoMassStructure::Complete;
    case design::Structure::TwoMassLoad:
      return TwoMassStructure::Load;
    default:
      break;
  }
  return TwoMassStructure::Partial;
}

// The design of the identified plant, its poles known within `confidence` (the
// identification's intervals, applied to the true axis' design too: one rule for both).
Design design_for(const plant_models::PlantParameters& plant, const nlohmann::json& confidence) {
  return plant.kind == plant_models::PlantKind::TwoMass
             ? two_mass_design(plant, confidence, std::nullopt)
             : rigid_design(plant);
}

// The design on the true axis that the identified one is compared with: by the same rule and,
// a two-mass axis, of the same structure (poles of two structures do not compare), else by
// the rule alone where that structure has no design on the true axis.
Design reference_design(const plant_models::PlantParameters& truth, const Design& identified,
                        const nlohmann::json& confidence) {
  if (truth.kind != plant_models::PlantKind::TwoMass) {
    return rigid_design(truth);
  }
  try {
    return two_mass_design(truth, confidence, two_mass_structure_of(identified));
  } catch (const design::DesignError&) {
    return two_mass_design(truth, confidence, std::nullopt);
  }
}

// The warning of a design whose poles the identification's intervals leave uncertain by more
// than the 5 % a comparison of poles needs, or none.
std::optional<std::string> uncertainty_warning(const PoleUncertainty& u,
                                               const nlohmann::json& confidence) {
  if (u.largest_shift <= kPoleTolerance) {
    return std::nullopt;
  }
  const std::optional<double> width = half_width_of(confidence, u.by);
  const std::string interval =
      width ? fmt::format("{} at an end of its interval, +-{:.3g}", u.by, *width)
            : fmt::format("{} undetermined by the experiment", u.by);
  const std::string by = std::isfinite(u.largest_shift)
                             ? fmt::format("up to {:.3g} %", 100.0 * u.largest_shift)
                             : std::string("any amount");
  return fmt::format(
      "the identification leaves the design's closed-loop poles uncertain by {} ({}; the gains "
      "held): the step, not the poles one by one, says how the design behaves; a longer or "
      "stronger experiment narrows them",
      by, interval);
}

nlohmann::json poles_json(const design::Roots& r) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : r) {
    out.push_back({p.real(), p.imag()});
  }
  return out;
}

// A verification step: the run, and its time to 90 % of the step. The compared rise time is
// that one: the run's own (to the crossing once it overshoots) jumps where the overshoot
// passes zero, and the crossing of a slow approach is ill-conditioned (a tangent).
struct StepRun {
  sil::SimulationResult result;
  std::optional<double> t_90;
};

// The first time the output reaches 90 % of the step, from the rows (between two of them,
// linearly: the rows are every switching, well below a millisecond apart).
class NinetyPercent {
 public:
  explicit NinetyPercent(double step) : level_(0.9 * step), up_(step >= 0.0) {}
  void row(const sil::TraceRow& r) {
    const double y = up_ ? r.theta - level_ : level_ - r.theta;
    if (!reached_ && y >= 0.0) {
      reached_ =
          before_y_ < 0.0 ? before_t_ + (r.t - before_t_) * (-before_y_) / (y - before_y_) : r.t;
    }
    before_t_ = r.t;
    before_y_ = y;
  }
  [[nodiscard]] std::optional<double> reached() const { return reached_; }

 private:
  double level_;
  bool up_;
  double before_t_ = 0.0, before_y_ = 0.0;
  std::optional<double> reached_;
};

// How long a verification step runs: slimo sil's default for it, and a two-mass axis' ringing.
double step_duration(const parameters::ParameterFile& set, double step) {
  return default_duration(set, step) +
         (set.plant.kind == plant_models::PlantKind::TwoMass ? kTwoMassRinging : 0.0);
}

// The step of `set` on the axis, changed by `axis` (the identified model instead of the true
// axis); `download`: on the drive (--bus, else its firmware in this process), the set
// written over the bus first, as to a bare drive; else a model's run, in this process.
StepRun step_run(const CommissionOptions& o, double step, const parameters::ParameterFile& set,
                 const AxisChange& axis, bool download, const std::string& candump,
                 nlohmann::json& extra) {
  SimulationOptions so = axis_options(o.axis);
  so.candump = candump;
  const firmware::ParameterSet firmware = parameters::to_valid_firmware(set, "the design");
  NinetyPercent ninety(step);
  sil::SimulationResult r = run_on_axis(
      "commission", so,
      [&](sil::HybridSetup& s) {
        axis(s);
        parameters::check_current_limit_fits_dac(firmware, s.dac.full_scale, "the design");
        s.parameters = firmware;
        s.identification.reset();
        s.setpoints = {{0.0, step}};
        s.duration = step_duration(set, step);
        s.recording.on_row = [&ninety](const sil::TraceRow& row) { ninety.row(row); };
      },
      download, extra, download ? o.axis.bus : std::string(can::kInprocBus));
  return {std::move(r), ninety.reached()};
}

// The step of `set` on a drive's own axis (--bus B without --sil), from where it stands.
StepRun drive_step_run(const CommissionOptions& o, double step,
                       const parameters::ParameterFile& set, const std::string& candump) {
  NinetyPercent ninety(step);
  DriveStepRequest r;
  r.bus = o.axis.bus;
  r.candump = candump;
  r.node = o.axis.node;
  r.set = parameters::to_valid_firmware(set, "the design");
  r.N_cap = set.plant.N_cap;
  r.step = step;
  r.duration = step_duration(set, step);
  sil::SimulationResult result =
      drive_step(r, [&ninety](const sil::TraceRow& row) { ninety.row(row); });
  return {std::move(result), ninety.reached()};
}

nlohmann::json step_json(const StepRun& run) {
  const sil::Metrics& m = run.result.metrics;
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"outcome", name_of(sil::outcome_of(run.result))},
          {"overshoot_pct", optional(m.overshoot_pct)},
          {"rise_time_s", optional(m.rise_time_s)},
          {"rise_time_90_s", optional(run.t_90)},
          {"settling_time_s", optional(m.settling_time_s)},
          {"final_error", m.final_error}};
}

// The checks of `measured` against `expected` (each a step_json): the overshoot and the rise
// time within their tolerances, both settled. Appends a sentence per failed check.
bool steps_agree(const nlohmann::json& measured, const nlohmann::json& expected,
                 const std::string& against, std::vector<std::string>& failed) {
  const std::size_t before = failed.size();
  if (measured["rise_time_90_s"].is_null() || expected["rise_time_90_s"].is_null()) {
    failed.push_back(fmt::format("the step did not reach 90 % ({}: {}, measured: {})", against,
                                 expected["outcome"].get<std::string>(),
                                 measured["outcome"].get<std::string>()));
    return false;
  }
  if (measured["outcome"] != "settled" || expected["outcome"] != "settled") {
    failed.push_back(fmt::format("the step did not settle ({}: {}, measured: {})", against,
                                 expected["outcome"].get<std::string>(),
                                 measured["outcome"].get<std::string>()));
    return false;
  }
  const double os =
      measured["overshoot_pct"].is_null() ? 0.0 : measured["overshoot_pct"].get<double>();
  const double os_expected =
      expected["overshoot_pct"].is_null() ? 0.0 : expected["overshoot_pct"].get<double>();
  if (std::abs(os - os_expected) > kOvershootTolerancePp) {
    failed.push_back(fmt::format("overshoot {:.3g} % against {:.3g} % ({}): beyond {} point", os,
                                 os_expected, against, kOvershootTolerancePp));
  }
  const double rise = measured["rise_time_90_s"].get<double>();
  const double rise_expected = expected["rise_time_90_s"].get<double>();
  if (std::abs(rise - rise_expected) > kRiseTolerance * rise_expected) {
    failed.push_back(fmt::format("rise time to 90 % {:.4g} s against {:.4g} s ({}): beyond {} %",
                                 rise, rise_expected, against, 100.0 * kRiseTolerance));
  }
  return failed.size() == before;
}

// A set's step on the true axis averaged over set points a quarter of a count apart (step + k/4
// count, k = 0..3): one step's overshoot moves by about a count with where the encoder's counts
// fall (on a 100-count step of a two-mass axis, a fifth of a count of set point moved it by
// 1.2 points), which a comparison of two designs must not read as theirs. Its outcome is
// "settled" when each step reached 90 %: the figures compared are the rise's and the
// overshoot's (whether a step settles, within a count's limit cycle, is the single step's).
// `first`: the step at `step` itself when it ran already (step_json's), else null.
nlohmann::json step_over_a_count(const CommissionOptions& o, double step,
                                 const parameters::ParameterFile& set, double N_cap,
                                 const nlohmann::json& first, nlohmann::json& extra) {
  constexpr int kOffsets = 4;
  double overshoot = 0.0, rise = 0.0;
  int settled = 0;
  for (int k = 0; k < kOffsets; ++k) {
    const double at = step + (step < 0.0 ? -1.0 : 1.0) * k / (kOffsets * N_cap);
    nlohmann::json one = k == 0 && !first.is_null()
                             ? first
                             : step_json(step_run(
                                   o, at, set, [](sil::HybridSetup&) {}, false, "", extra));
    if (one["rise_time_90_s"].is_null()) {
      return one;  // steps_agree says it did not rise
    }
    overshoot += one["overshoot_pct"].is_null() ? 0.0 : one["overshoot_pct"].get<double>();
    rise += one["rise_time_90_s"].get<double>();
    settled += one["outcome"] == "settled" ? 1 : 0;
  }
  return {{"outcome", "settled"},
          {"overshoot_pct", overshoot / kOffsets},
          {"rise_time_90_s", rise / kOffsets},
          {"set_points", kOffsets},
          {"steps_settled", settled}};
}

// The candump log of the verification beside the experiment's: LOG-verification.EXT.
std::string verification_log(const std::string& candump) {
  if (candump.empty()) {
    return "";
  }
  const std::filesystem::path p = candump;
  return (p.parent_path() / (p.stem().string() + "-verification" + p.extension().string()))
      .string();
}

nlohmann::json design_json(const Design& d) {
  nlohmann::json gains = nlohmann::json::object();
  for (const auto& [name, value] : d.result.gains.named()) {
    gains[name] = value;
  }
  return {{"structure", design::info(d.result.request.structure).name},
          {"speed_limit", d.speed_limit},
          {"poles", poles_json(d.result.request.poles)},
          {"poles_chosen", d.poles_chosen},
          {"closed_loop_poles", poles_json(d.result.sampled_closed_loop_poles)},
          {"gains", gains}};
}

std::string step_text(const nlohmann::json& s) {
  const auto number = [&](const char* key, const char* format) {
    return s[key].is_null() ? std::string("none")
                            : fmt::format(fmt::runtime(format), s[key].get<double>());
  };
  return fmt::format("overshoot {}, rise to 90 % {}, settling {} ({})",
                     number("overshoot_pct", "{:.3g} %"), number("rise_time_90_s", "{:.4g} s"),
                     number("settling_time_s", "{:.4g} s"), s["outcome"].get<std::string>());
}

// A step's overshoot, or its outcome when it did not settle.
std::string overshoot_text(const nlohmann::json& s) {
  if (s["outcome"] != "settled") {
    return s["outcome"].get<std::string>();
  }
  return s["overshoot_pct"].is_null() ? std::string("none")
                                      : fmt::format("{:.3g} %", s["overshoot_pct"].get<double>());
}

// The identified parameters the report names, each with its interval, per-unit or in SI.
std::string identified_text(const nlohmann::json& identified) {
  const auto& p = identified["parameters"];
  const auto& h = identified["confidence"];
  const bool si = identified["units"] == "si";
  struct Shown {
    const char* key;
    const char* si_key;
    const char* unit;
    const char* si_unit;
  };
  static const std::vector<Shown> kRigid = {
      {"T_m", "J_kg_m2", " s", " kg m^2"},
      {"coulomb", "coulomb_Nm", "", " N m"},
      {"resistant_torque", "resistant_torque_Nm", "", " N m"}};
  static const std::vector<Shown> kTwoMass = {{"T_M", "J_M_kg_m2", " s", " kg m^2"},
                                              {"T_L", "J_L_kg_m2", " s", " kg m^2"},
                                              {"k_t", "K_theta_Nm_per_rad", "", " N m/rad"},
                                              {"delta_0", "delta_0", "", ""},
                                              {"coulomb", "coulomb_Nm", "", " N m"}};
  std::string text;
  for (const auto& s : identified["kind"] == "rigid" ? kRigid : kTwoMass) {
    const char* key = si ? s.si_key : s.key;
    text += fmt::format("{}{} {:.5g}{} +- {:.2g}", text.empty() ? "" : ", ", key,
                        p[key].get<double>(), si ? s.si_unit : s.unit, h[key].get<double>());
  }
  return text;
}

std::string report_text(const nlohmann::json& j) {
  const auto& d = j["design"];
  std::string gains;
  for (const auto& [name, value] : d["gains"].items()) {
    gains += fmt::format("{}{} {:.5g}", gains.empty() ? "" : ", ", name, value.get<double>());
  }
  const bool si = j["units"] == "si";
  std::string text = fmt::format(
      "slimo commission: the {} axis from {}, step {:.6g}{} ({})\n"
      "  identified         {}\n"
      "  design             {}, speed limit {}; poles {}\n"
      "  gains              {}\n"
      "  downloaded         the parameter set, over the bus (words, CRC commit)\n"
      "  predicted step     {}\n"
      "  measured step      {}\n",
      j["identified"]["kind"].get<std::string>(), source_text(j["identified"]),
      j[si ? "step_rad" : "step"].get<double>(), si ? " rad" : "",
      j["step_chosen"].get<std::string>(), identified_text(j["identified"]),
      d["structure"].get<std::string>(), d["speed_limit"].get<std::string>(),
      d["poles_chosen"].get<std::string>(), gains, step_text(j["predicted"]),
      step_text(j["measured"]));
  if (j.contains("true_axis")) {
    const auto& t = j["true_axis"];
    text += fmt::format(
        "  true-axis design   poles within {:.3g} % of the design on the true axis; its step: {}\n"
        "  over a count       overshoot {} against {} (the identified design's and the true "
        "one's, over 4 set points a quarter count apart)\n",
        100.0 * t["largest_pole_error"].get<double>(), step_text(t["step"]),
        overshoot_text(t["step_over_a_count"]["identified_design"]),
        overshoot_text(t["step_over_a_count"]["true_design"]));
  }
  for (const auto& w : j["warnings"]) {
    text += fmt::format("  warning: {}\n", w.get<std::string>());
  }
  for (const auto& f : j["failed_checks"]) {
    text += fmt::format("  failed: {}\n", f.get<std::string>());
  }
  return text + fmt::format("  verdict            {}\n", j["verdict"].get<std::string>());
}

// The report in SI on the identified plant's bases (--units si): the identification as
// `slimo identify --units si` gives it, the gains as `slimo design --units si`, the step and
// the steps' final errors in rad (sil/output_units.hpp); times, overshoots and poles keep
// their units.
void report_in_si(nlohmann::json& j, const plant_models::PlantParameters& plant, double k_i) {
  const sil::OutputUnits u = sil::si_units(plant, k_i, false);
  j["identified"] = identification_in_si(j["identified"], plant);
  j["design"]["gains"] = design::gains_in_si(j["design"]["gains"], plant, false);
  for (const char* step : {"predicted", "measured"}) {
    sil::convert_result(j[step], u);
  }
  if (j.contains("true_axis")) {
    sil::convert_result(j["true_axis"]["step"], u);
  }
  sil::convert_result(j, u);  // "step" -> "step_rad", "units"
}

ExitStatus verdict_status(const std::string& verdict) {
  if (verdict == "commissioned") {
    return kExitOk;
  }
  return verdict == "faulted" ? kExitRunFailed : kExitDivergence;
}

// The SIL's axis as identified: the plant, its friction (stiction: the Coulomb friction), the
// rigid axis' resistant torque.
void identified_axis(sil::HybridSetup& s, const plant_models::PlantParameters& identified,
                     const Identification& found) {
  const plant_models::PlantFileDefaults& f = identified.defaults;
  s.plant = identified;
  s.friction = {f.viscous, f.coulomb, f.stiction};
  s.motor_friction = {0.0, f.motor_coulomb, f.motor_stiction};
  s.resistant_torque.clear();
  if (const auto* rigid = std::get_if<RigidIdentification>(&found)) {
    s.resistant_torque = {{0.0, rigid->estimate.resistant_torque}};
  }
}

// The verification step when --step is not given, and why. A rigid axis: the thesis bench's
// 25 (fig. 5.34: the limiters and the speed segments are part of what is verified). A
// two-mass axis: its structures are linear designs (6.10, 6.12; the thesis' steps of fig.
// 6.19 are 0.04), so a step whose position error asks K_thetaL step = half the current limit,
// and at least kSettlingCounts encoder counts, so that the 2 % band holds two of them.
std::pair<double, std::string> verification_step(const Design& d,
                                                 const plant_models::PlantParameters& plant) {
  constexpr double kRigidStep = 25.0, kLinearShare = 0.5, kSettlingCounts = 100.0;
  const double* k_theta = d.result.gains.find("K_thetaL");
  if (plant.kind != plant_models::PlantKind::TwoMass || k_theta == nullptr || *k_theta == 0.0) {
    return {kRigidStep, "the thesis bench's, fig. 5.34"};
  }
  const double linear = kLinearShare * d.limits.i_max / std::abs(*k_theta);
  const double counted = kSettlingCounts / plant.N_cap;
  return linear >= counted
             ? std::pair{linear, std::string("K_thetaL step = half the current limit: the "
                                             "linear design's range (6.10, 6.12)")}
             : std::pair{counted, fmt::format("{:g} encoder counts, the smallest step whose 2 % "
                                              "band holds two of them",
                                              kSettlingCounts)};
}

int commission(const CommissionOptions& o) {
  if (!o.axis.sil && !on_drive(o.axis)) {
    throw std::runtime_error(
        "give --sil (the simulated axis; with --bus B the drive's firmware on a board against "
        "it) or --bus B (a drive on its own axis)");
  }
  check_sources(o.axis);
  const AxisKind kind = axis_kind(o.axis, known_plant(o.axis));
  io::check_distinct({{"--experiment", o.axis.experiment},
                      {"--candump", o.axis.candump},
                      {"the verification's candump", verification_log(o.axis.candump)},
                      {"--out", o.axis.out},
                      {"--params-out", o.params_out}});
  Experiment e;
  Identification found;
  if (const ExitStatus failed = identify_axis("commission", o.axis, kind, e, found);
      failed != kExitOk) {
    return failed;
  }
  const plant_models::PlantParameters identified = identified_plant(e, found);
  nlohmann::json j;
  j["identified"] = identification_json(o.axis, e, found);
  const nlohmann::json confidence = j["identified"]["confidence"];
  const Design design = design_for(identified, confidence);
  const auto [step, step_why] =
      o.step ? std::pair{*o.step, std::string("--step")} : verification_step(design, identified);
  j["step"] = step;
  j["step_chosen"] = step_why;
  j["units"] = "pu";
  j["design"] = design_json(design);
  nlohmann::json extra;
  const StepRun predicted = step_run(
      o, step, design.set, [&](sil::HybridSetup& s) { identified_axis(s, identified, found); },
      false, "", extra);
  std::optional<StepRun> measured_run;
  try {
    measured_run = on_drive(o.axis)
                       ? drive_step_run(o, step, design.set, verification_log(o.axis.candump))
                       : step_run(
                             o, step, design.set, [](sil::HybridSetup&) {}, true,
                             verification_log(o.axis.candump), extra);
  } catch (const ExperimentFailed& failed) {  // a drive's link failed, or it fell silent
    report_failure("commission", kExitRunFailed,
                   fmt::format("the verification step: {}", failed.what()));
    return kExitRunFailed;
  }
  const StepRun& measured = *measured_run;
  j["predicted"] = step_json(predicted);
  j["measured"] = step_json(measured);
  j["foreign_frames"] = extra.value("foreign_frames", nlohmann::json());
  std::vector<std::string> failed;
  std::string verdict = "commissioned";
  const sil::Outcome outcome = sil::outcome_of(measured.result);
  if (outcome == sil::Outcome::Faulted || outcome == sil::Outcome::Aborted) {
    failed.push_back(experiment_failure(measured.result));
    verdict = "faulted";
  } else if (!steps_agree(j["measured"], j["predicted"], "predicted", failed)) {
    verdict = "mismatch";
  }
  if (e.truth) {  // the SIL knows the axis: the design on it, for the accuracy of the whole
    const Design reference = reference_design(e.truth->plant, design, confidence);
    const StepRun truth = step_run(
        o, step, reference.set, [](sil::HybridSetup&) {}, false, "", extra);
    const double pole_error = largest_pole_error(poles_on(design, e.truth->plant),
                                                 reference.result.sampled_closed_loop_poles);
    nlohmann::json& t = j["true_axis"];
    t["largest_pole_error"] = pole_error;
    t["poles"] = poles_json(reference.result.sampled_closed_loop_poles);
    t["step"] = step_json(truth);
    // The designs compared over a count of set points: the identified one and the true one.
    const double N_cap = e.truth->plant.N_cap;
    t["step_over_a_count"] = {
        {"identified_design",
         step_over_a_count(o, step, design.set, N_cap, nlohmann::json(), extra)},
        {"true_design", step_over_a_count(o, step, reference.set, N_cap, t["step"], extra)}};
    std::vector<std::string> against;
    t["step_agrees"] = steps_agree(
        t["step_over_a_count"]["identified_design"], t["step_over_a_count"]["true_design"],
        "the design on the true axis, over a count of set points", against);
    t["checks_failed"] = against;
    t["poles_agree"] = pole_error <= kPoleTolerance;
  }
  j["warnings"] = j["identified"]["warnings"];
  const PoleUncertainty uncertain = pole_uncertainty(design, identified, confidence);
  j["design"]["pole_uncertainty"] = {
      {"largest_pole_shift", std::isfinite(uncertain.largest_shift)
                                 ? nlohmann::json(uncertain.largest_shift)
                                 : nlohmann::json(nullptr)},
      {"by", uncertain.by}};
  if (const auto warning = uncertainty_warning(uncertain, confidence)) {
    j["warnings"].push_back(*warning);
  }
  j["failed_checks"] = failed;
  j["verdict"] = verdict;
  j["plant_file"] = o.axis.out.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.axis.out);
  j["parameter_file"] =
      o.params_out.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.params_out);
  if (!o.axis.out.empty()) {
    io::write_file(o.axis.out, plant_file_text(e, found));
  }
  if (!o.params_out.empty()) {
    parameters::write_parameter_file(o.params_out, design.set);
  }
  if (o.axis.units == "si") {
    report_in_si(j, identified, design.result.gains.record.k_i);
  }
  std::cout << (o.axis.json ? j.dump(2) + "\n" : report_text(j));
  const ExitStatus status = verdict_status(verdict);
  if (status != kExitOk) {
    report_failure("commission", status,
                   fmt::format("the verification step: {}", fmt::join(failed, "; ")));
  }
  return status;
}

}  // namespace

void add_commission_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CommissionOptions>();
  CLI::App* cmd = app.add_subcommand(
      "commission",
      "commission an axis: identify it (slimo identify), design its controller from the "
      "identified plant, download the set over the bus, make a verification step, report");
  cmd->footer(
      "The design follows the thesis' rules for the rigid axis: the position controller with "
      "integrator (5.5), the default poles (the thesis' scaled to the plant's quantization, "
      "5.4.6), six speed-limit segments when they fit, else a fixed limit; for the two-mass axis: "
      "the partial structure (6.12), rho the largest at which its four aligned poles (6.12.2) "
      "leave no computed pole slower and the identification's intervals move no pole more than "
      "3 %; the complete structure (6.10.5) where the partial cannot keep its gains within their "
      "maxima. The predicted step is the SIL's on the identified model; "
      "the measured one the drive's on the axis after the download: the simulated axis (--sil), "
      "or a drive's own (--bus B without --sil: the step from where the axis stands, its "
      "figures from the drive's telemetry). In the SIL the design on the true axis is compared "
      "too (poles; the steps of both designs averaged over four set points a quarter count "
      "apart, as one step's overshoot moves with where the counts fall). The step (--step): by "
      "default 25 (the "
      "thesis bench's) on a rigid axis, on a two-mass axis one in the linear design's range "
      "(K_thetaL step = half the current limit, at least 100 encoder counts).\n"
      "Exit status: 0 commissioned (the measured step within 1 point of overshoot and 10 % of "
      "rise time of the prediction); 1 a mismatch; 2 bad input; 3 the experiment or the step "
      "faulted (or a drive's link failed); 5 the experiment does not determine the plant.");
  IdentifyOptions& a = o->axis;
  add_axis_flags(*cmd, a,
                 "record the experiment's bus traffic; the verification's (the download and the "
                 "step) goes to LOG-verification beside it");
  cmd->add_option("--step", o->step,
                  "the verification step's set point theta_c (per-unit; default: 25 on a rigid "
                  "axis, the linear range on a two-mass one)")
      ->check(bounded_number_check(-sil::kMaxSetpoint, sil::kMaxSetpoint, "a per-unit position"));
  cmd->add_option("--out", a.out, "write the identified plant as a plant file (TOML)");
  cmd->add_option("--params-out", o->params_out, "write the designed parameter set (TOML)");
  cmd->add_flag("--json", a.json, "print the report as JSON");
  cmd->add_option("--units", a.units,
                  "the report per-unit (pu) or in SI on the identified plant's bases (si: the "
                  "identification as slimo identify's, the gains as slimo design's, the step in "
                  "rad)")
      ->check(units_check())
      ->capture_default_str();
  cmd->callback(
      [o, &exit_code] { exit_code = report_errors("commission", [&] { return commission(*o); }); });
}

}  // namespace slimo::cli
