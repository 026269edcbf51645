#include "parameters/experiment_file.hpp"

#include <string_view>

#include <fmt/format.h>

#include "firmware/enum_names.hpp"
#include "parameters/toml_reader.hpp"

namespace slimo::parameters {

namespace {

// The float fields of the set by their keys.
struct FloatField {
  const char* key;
  float firmware::IdentificationSet::*member;
};

constexpr FloatField kFields[] = {
    {"amplitude", &firmware::IdentificationSet::amplitude},
    {"duration", &firmware::IdentificationSet::duration},
    {"travel", &firmware::IdentificationSet::travel},
    {"speed_limit", &firmware::IdentificationSet::speed_limit},
    {"period", &firmware::IdentificationSet::period},
    {"f_start", &firmware::IdentificationSet::f_start},
    {"f_end", &firmware::IdentificationSet::f_end},
    {"k_p", &firmware::IdentificationSet::k_p},
    {"k_d", &firmware::IdentificationSet::k_d},
};

std::string kinds() {
  std::string out;
  for (const auto& e : EnumNames<firmware::ExcitationKind>::entries) {
    out.append(out.empty() ? "" : ", ").append(e.name);
  }
  return out;
}

// The key of the file that holds a refused field.
std::string_view key_of(firmware::IdentificationField f) {
  using F = firmware::IdentificationField;
  switch (f) {
    case F::Frequencies:
      return "f_start";
    case F::Centring:
      return "k_p";
    default:
      return name_of(f);
  }
}

}  // namespace

std::string ExperimentFile::where(firmware::IdentificationField f) const {
  const std::string_view key = key_of(f);
  if (path.empty()) {
    return fmt::format("the default experiment's {}", key);
  }
  const auto line = lines.find(key);
  return line != lines.end() ? fmt::format("{}:{}: {}", path, line->second, key)
                             : fmt::format("{} ({}: the default)", path, key);
}

ExperimentFile read_experiment_file(const std::filesystem::path& path,
                                    const firmware::IdentificationSet& defaults) {
  const TomlReader r(path.string());
  const toml::table root = r.parse();
  r.only(root, "top level", {"experiment"});
  const toml::table& t = r.table(root, "experiment", "top level");
  KeySet keys{"kind"};
  for (const auto& f : kFields) {
    keys.emplace(f.key);
  }
  r.only(t, "experiment", keys);
  ExperimentFile out{defaults, path.string(), {}};
  if (t.contains("kind")) {
    const auto kind = parse_name<firmware::ExcitationKind>(r.text(t, "kind", "experiment"));
    if (!kind) {
      r.fail(*t.get("kind"), fmt::format("'kind' in [experiment] is one of {}", kinds()));
    }
    out.set.kind = *kind;
  }
  for (const auto& f : kFields) {
    if (t.contains(f.key)) {
      out.set.*f.member = static_cast<float>(r.real(t, f.key, "experiment"));
    }
  }
  for (const auto& [key, node] : t) {
    out.lines.emplace(key.str(), static_cast<int>(node.source().begin.line));
  }
  firmware::seal(out.set);
  return out;
}

std::optional<std::string> experiment_refusal(const ExperimentFile& e,
                                              const firmware::ParameterSet& p, float theta_0) {
  using F = firmware::IdentificationField;
  const firmware::IdentificationSet& s = e.set;
  const F field = firmware::validate(s, p, theta_0);
  const auto said = [&](const std::string& why) {
    return fmt::format("{}: refused by the drive: {}", e.where(field), why);
  };
  switch (field) {
    case F::None:
      return std::nullopt;
    case F::Amplitude:
      return said(fmt::format("amplitude {} must be in (0, k_i i_max = {}]", s.amplitude,
                              p.gains.k_i * p.i_max));
    case F::Duration:
      return said(fmt::format("duration {} s must be in (0, {}] s", s.duration,
                              firmware::kMaxIdentificationDuration));
    case F::Travel:
      return said(fmt::format(
          "the window {} +- travel {} must be > 0 and inside the drive's travel [{}, {}]", theta_0,
          s.travel, p.travel_min, p.travel_max));
    case F::SpeedLimit:
      return said(
          fmt::format("speed_limit {} must be in (0, max_speed = {}]", s.speed_limit, p.max_speed));
    case F::Period:
      return said(fmt::format("period {} s must be in [T_E = {} s, duration = {} s]", s.period,
                              p.T_E, s.duration));
    case F::Frequencies:
      return said(
          fmt::format("a chirp needs 0 < f_start ({} Hz) < f_end ({} Hz) <= 1/(2 T_E) = {} Hz",
                      s.f_start, s.f_end, 0.5F / p.T_E));
    case F::Centring:
      return said(fmt::format("k_p {} and k_d {} must be finite and >= 0", s.k_p, s.k_d));
    case F::Magic:
    case F::Crc:
    case F::Kind:
    case F::Reserved:
      break;
  }
  return said("the set is not sealed as the drive reads it");
}

}  // namespace slimo::parameters
