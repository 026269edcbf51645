#include "sil/parameters/plant_file.hpp"

#include <fmt/format.h>

#include "sil/parameters/toml_reader.hpp"

namespace slimo::parameters {

plant_models::DatasheetMotor read_datasheet_file(const std::filesystem::path& path) {
  const TomlReader r(path.string());
  const toml::table root = r.parse();
  r.only(root, "top level", {"datasheet"});
  const toml::table& t = r.table(root, "datasheet", "top level");
  r.only(t, "datasheet",
         {"name", "R", "L", "J", "torque_constant", "U_n", "I_n", "Omega_n", "Theta_n",
          "counts_per_turn", "bridge_voltage", "delta_sh"});
  plant_models::DatasheetMotor m;
  m.name = t.contains("name") ? r.text(t, "name", "datasheet") : path.stem().string();
  m.R = r.real(t, "R", "datasheet");
  m.L = r.real(t, "L", "datasheet");
  m.J = r.real(t, "J", "datasheet");
  m.torque_constant = r.real(t, "torque_constant", "datasheet");
  m.U_n = r.real(t, "U_n", "datasheet");
  m.I_n = r.real(t, "I_n", "datasheet");
  m.Omega_n_rpm = r.real(t, "Omega_n", "datasheet");
  m.Theta_n_turn = r.real(t, "Theta_n", "datasheet");
  m.counts_per_turn = r.real(t, "counts_per_turn", "datasheet");
  if (t.contains("bridge_voltage")) {
    m.bridge_voltage = r.real(t, "bridge_voltage", "datasheet");
  }
  if (t.contains("delta_sh")) {
    m.delta_sh = r.real(t, "delta_sh", "datasheet");
  }
  return m;
}

}  // namespace slimo::parameters
