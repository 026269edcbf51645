#include "parameters/parameter_file.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "io/output_file.hpp"
#include "parameters/toml_reader.hpp"

namespace slimo::parameters {

namespace {

// Shortest round-trip text of a double that TOML reads as a float.
std::string number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) {
    s += ".0";
  }
  return s;
}

// The value of an enumerated key; an unknown name is an error listing the valid ones.
template <typename E>
E enumerated(const TomlReader& r, const toml::table& t, std::string_view key,
             std::string_view section) {
  const std::string text = r.text(t, key, section);
  const auto value = parse_name<E>(text);
  if (!value) {
    r.fail(*t.get(key),
           fmt::format("unknown {} '{}' ({})", key, text, fmt::join(names_of<E>(), ", ")));
  }
  return *value;
}

}  // namespace

ParameterFile from_design(const design::DesignResult& d, const design::DesignAnalysis& a,
                          const design::Limits& limits) {
  ParameterFile p;
  p.plant = d.request.plant;
  p.structure = d.request.structure;
  p.method = d.request.method;
  p.speed_model = d.speed_model;
  p.T_E = d.request.T_E;
  p.kw = design::describe(d.request.kw);
  p.gains = d.gains;
  p.limits = limits;
  p.k_mn = a.k_mn;
  p.speed_segments = a.segments;
  // The file's segment_count is the number of segments it lists (what the drive runs), not
  // the count requested of a fixed limit.
  p.limits.segment_count = static_cast<int>(a.segments.size());
  // A design on the instantaneous speed (chapter 5) runs with the digital observer, which
  // gives it quasi-instantaneously (3.10); a design that modelled the difference runs with it.
  p.measurement.speed_source = d.speed_model == design::SpeedModel::Difference
                                   ? firmware::SpeedSource::Difference
                                   : firmware::SpeedSource::Observer;
  return p;
}

std::string to_toml(const ParameterFile& p) {
  std::string out;
  const auto line = [&out](std::string_view key, const std::string& value) {
    out += fmt::format("{} = {}\n", key, value);
  };
  const auto quoted = [](std::string_view s) { return fmt::format("\"{}\"", s); };
  out += "# slimo parameter set (thesis U. Benz, EPFL 862): per-unit values, times in seconds.\n";
  line("format_version", std::to_string(kFormatVersion));
  out += "\n[plant]\n";
  line("kind", quoted(name_of(p.plant.kind)));
  line("preset", quoted(p.plant.preset));
  for (const auto* d : plant_models::parameters_of(p.plant.kind)) {
    line(d->name, number(plant_models::get_parameter(p.plant, *d)));
  }
  out += "\n[controller]\n";
  line("structure", quoted(design::info(p.structure).name));
  line("method", quoted(name_of(p.method)));
  line("speed_model", quoted(name_of(p.speed_model)));
  line("te", number(p.T_E));
  line("kw", quoted(p.kw));
  out += "\n[controller.gains]\n";
  for (const auto& [name, value] : p.gains.named()) {
    line(name, number(value));
  }
  out += "\n[limits]\n";
  line("i_max", number(p.limits.i_max));
  line("speed_limit", quoted(name_of(p.limits.speed_limit)));
  line("n_max", number(p.limits.n_max));
  line("segment_count", std::to_string(p.limits.segment_count));
  line("m_r_max", number(p.limits.m_r_max));
  line("k_mn", number(p.k_mn));
  if (p.limits.speed_limit == firmware::SpeedLimitMode::BrakingCurve) {
    line("braking_current", number(p.limits.braking_current));
  }
  for (const auto& s : p.speed_segments) {
    out += "\n[[limits.speed_segments]]  # x_lim = c + p |e| for |e| >= e_start (2.23)\n";
    line("e_start", number(s.e_start));
    line("c", number(s.c));
    line("p", number(s.p));
  }
  out += "\n[measurement]\n";
  line("speed_source", quoted(name_of(p.measurement.speed_source)));
  line("speed_difference_samples", std::to_string(p.measurement.difference_samples));
  const auto& poles = p.measurement.observer_poles;
  line("observer_poles",
       fmt::format("[{}, {}, {}]", number(poles[0]), number(poles[1]), number(poles[2])));
  out += "\n[supervisor]\n";
  line("fault_action", quoted(name_of(p.supervisor.fault_action)));
  line("travel_min", number(p.supervisor.travel_min));
  line("travel_max", number(p.supervisor.travel_max));
  line("max_speed", number(p.supervisor.max_speed));
  line("command_timeout", number(p.supervisor.command_timeout));
  line("stop_ramp_time", number(p.supervisor.stop_ramp_time));
  return out;
}

void write_parameter_file(const std::filesystem::path& path, const ParameterFile& p) {
  io::write_file(path, to_toml(p));
}

namespace {

plant_models::PlantParameters read_plant(const TomlReader& r, const toml::table& t) {
  const std::string kind = r.text(t, "kind", "plant");
  if (kind != "rigid" && kind != "two-mass") {
    r.fail(*t.get("kind"), fmt::format("unknown plant kind '{}' (rigid or two-mass)", kind));
  }
  auto plant = plant_models::preset(kind);
  std::set<std::string, std::less<>> allowed{"kind", "preset"};
  for (const auto* d : plant_models::parameters_of(plant->kind)) {
    allowed.emplace(d->name);
  }
  r.only(t, "plant", allowed);
  plant->preset = r.text(t, "preset", "plant");
  for (const auto* d : plant_models::parameters_of(plant->kind)) {
    const double v = r.real(t, d->name, "plant");
    if (const auto problem = plant_models::set_parameter(*plant, d->name, v)) {
      r.fail(*t.get(d->name), *problem);
    }
  }
  return *plant;
}

void read_controller(const TomlReader& r, const toml::table& t, ParameterFile& p) {
  r.only(t, "controller", {"structure", "method", "speed_model", "te", "kw", "gains"});
  p.structure = enumerated<design::Structure>(r, t, "structure", "controller");
  if (design::info(p.structure).plant != p.plant.kind) {
    r.fail(*t.get("structure"), fmt::format("structure {} does not fit the {} plant",
                                            name_of(p.structure), name_of(p.plant.kind)));
  }
  const std::string method = r.text(t, "method", "controller");
  const auto m = parse_name<design::Method>(method);
  if (!m) {
    r.fail(*t.get("method"), fmt::format("unknown method '{}'", method));
  }
  p.method = *m;
  const std::string speed = r.text(t, "speed_model", "controller");
  const auto sm = parse_name<design::SpeedModel>(speed);
  if (!sm) {
    r.fail(*t.get("speed_model"), fmt::format("unknown speed model '{}'", speed));
  }
  p.speed_model = *sm;
  p.T_E = r.real(t, "te", "controller");
  if (!(p.T_E > 0.0)) {
    r.fail(*t.get("te"), "te must be > 0");
  }
  p.kw = r.text(t, "kw", "controller");
  const toml::table& gains = r.table(t, "gains", "controller");
  // The keys are the names the structure's row of the table shows its gains under.
  const auto names = design::gain_names(p.structure);
  for (const auto& [key, node] : gains) {
    if (std::find(names.begin(), names.end(), key.str()) == names.end()) {
      r.fail(node, fmt::format("unknown key '{}' in [controller.gains]: the {} structure's gains "
                               "are {}",
                               key.str(), name_of(p.structure), fmt::join(names, ", ")));
    }
  }
  p.gains = {};
  p.gains.structure = p.structure;
  for (const auto name : names) {
    *p.gains.find(name) = r.real(gains, name, "controller.gains");
  }
}

void read_segments(const TomlReader& r, const toml::table& t, ParameterFile& p) {
  const toml::node* segments = t.get("speed_segments");
  if (segments == nullptr) {
    return;
  }
  if (!segments->is_array_of_tables()) {
    r.fail(*segments, "speed_segments must be an array of tables ([[limits.speed_segments]])");
  }
  double previous_e = -1.0;
  for (const auto& node : *segments->as_array()) {
    const toml::table& s = *node.as_table();
    r.only(s, "limits.speed_segments", {"e_start", "c", "p"});
    const design::SpeedLimitSegment seg{r.real(s, "e_start", "limits.speed_segments"),
                                        r.real(s, "c", "limits.speed_segments"),
                                        r.real(s, "p", "limits.speed_segments")};
    if (previous_e < 0.0 ? seg.e_start != 0.0 : seg.e_start <= previous_e) {
      r.fail(s, "speed_segments must start at e_start = 0 and be ordered by increasing e_start");
    }
    previous_e = seg.e_start;
    p.speed_segments.push_back(seg);
  }
}

// braking_current belongs to the braking curve: required with it, refused without it.
void read_braking_current(const TomlReader& r, const toml::table& t, ParameterFile& p) {
  const bool curve = p.limits.speed_limit == firmware::SpeedLimitMode::BrakingCurve;
  const toml::node* given = t.get("braking_current");
  if (!curve) {
    if (given != nullptr) {
      r.fail(*given, "braking_current is the braking curve's (speed_limit = \"braking-curve\")");
    }
    return;
  }
  if (given == nullptr) {
    r.missing(t, "limits", "braking_current");
  }
  p.limits.braking_current = r.real(t, "braking_current", "limits");
  if (!(p.limits.braking_current > 0.0) || p.limits.braking_current > p.limits.i_max) {
    r.fail(*given, fmt::format("braking_current = {} must be in (0, i_max = {}]",
                               p.limits.braking_current, p.limits.i_max));
  }
}

void read_limits(const TomlReader& r, const toml::table& t, ParameterFile& p) {
  r.only(t, "limits",
         {"i_max", "speed_limit", "n_max", "segment_count", "m_r_max", "k_mn", "speed_segments",
          "braking_current"});
  p.limits.i_max = r.real(t, "i_max", "limits");
  if (!(p.limits.i_max > 0.0)) {
    r.fail(*t.get("i_max"), "i_max must be > 0");
  }
  p.limits.speed_limit = enumerated<firmware::SpeedLimitMode>(r, t, "speed_limit", "limits");
  p.limits.n_max = r.real(t, "n_max", "limits");
  const auto count = r.integer(t, "segment_count", "limits");
  if (count < 0 || count > firmware::kMaxSegments) {
    r.fail(*t.get("segment_count"),
           fmt::format("segment_count must be 0 to {} (the segments the firmware holds)",
                       firmware::kMaxSegments));
  }
  p.limits.segment_count = static_cast<int>(count);
  p.limits.m_r_max = r.real(t, "m_r_max", "limits");
  p.k_mn = r.real(t, "k_mn", "limits");
  read_braking_current(r, t, p);
  read_segments(r, t, p);
  const auto listed = static_cast<std::int64_t>(p.speed_segments.size());
  if (p.limits.segment_count != listed) {
    r.fail(*t.get("segment_count"),
           fmt::format("segment_count = {} but {} [[limits.speed_segments]] are listed: make them "
                       "agree (the drive runs exactly the segments listed)",
                       p.limits.segment_count, listed));
  }
}

void read_measurement(const TomlReader& r, const toml::table& t, ParameterFile& p) {
  r.only(t, "measurement", {"speed_source", "speed_difference_samples", "observer_poles"});
  p.measurement.speed_source =
      enumerated<firmware::SpeedSource>(r, t, "speed_source", "measurement");
  const auto m = r.integer(t, "speed_difference_samples", "measurement");
  if (m < 1 || m > firmware::kMaxDifferenceSamples) {
    r.fail(
        *t.get("speed_difference_samples"),
        fmt::format("speed_difference_samples must be 1 to {}", firmware::kMaxDifferenceSamples));
  }
  p.measurement.difference_samples = static_cast<int>(m);
  const toml::node* poles = t.get("observer_poles");
  if (poles == nullptr) {
    r.missing(t, "measurement", "observer_poles");
  }
  const toml::array* a = poles->as_array();
  if (a == nullptr || a->size() != 3) {
    r.fail(*poles, "observer_poles must be an array of three poles [rad/s]");
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const auto v = a->get(i)->value<double>();
    if (!v || !std::isfinite(*v) || *v >= 0.0) {
      r.fail(*a->get(i), "observer_poles must be finite and < 0 (rad/s)");
    }
    p.measurement.observer_poles[i] = *v;
  }
}

void read_supervisor(const TomlReader& r, const toml::table& t, ParameterFile& p) {
  r.only(t, "supervisor",
         {"fault_action", "travel_min", "travel_max", "max_speed", "command_timeout",
          "stop_ramp_time"});
  p.supervisor.fault_action = enumerated<firmware::FaultAction>(r, t, "fault_action", "supervisor");
  p.supervisor.travel_min = r.real(t, "travel_min", "supervisor");
  p.supervisor.travel_max = r.real(t, "travel_max", "supervisor");
  p.supervisor.max_speed = r.real(t, "max_speed", "supervisor");
  p.supervisor.command_timeout = r.real(t, "command_timeout", "supervisor");
  p.supervisor.stop_ramp_time = r.real(t, "stop_ramp_time", "supervisor");
}

}  // namespace

ParameterFile read_parameter_file(const std::filesystem::path& path) {
  const TomlReader r(path.string());
  const toml::table root = r.parse();
  r.only(root, "top level",
         {"format_version", "plant", "controller", "limits", "measurement", "supervisor"});
  const auto version = r.integer(root, "format_version", "top level");
  if (version != kFormatVersion) {
    r.fail(*root.get("format_version"),
           fmt::format("format_version {} is not supported (this build reads {})", version,
                       kFormatVersion));
  }
  ParameterFile p;
  p.plant = read_plant(r, r.table(root, "plant", "top level"));
  read_controller(r, r.table(root, "controller", "top level"), p);
  read_limits(r, r.table(root, "limits", "top level"), p);
  read_measurement(r, r.table(root, "measurement", "top level"), p);
  read_supervisor(r, r.table(root, "supervisor", "top level"), p);
  return p;
}

}  // namespace slimo::parameters
