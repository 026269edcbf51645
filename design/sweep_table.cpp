#include "design/sweep_table.hpp"

#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "design/design_error.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::design {

namespace {

constexpr std::string_view kFormat = "slimo sweep 1";
constexpr std::uint32_t kNoShard = std::numeric_limits<std::uint32_t>::max();

nlohmann::json axis_json(const std::optional<GridAxis>& a) {
  if (!a) {
    return nullptr;
  }
  return {{"name", a->name}, {"lo", a->lo}, {"hi", a->hi}, {"step", a->step}};
}

std::optional<GridAxis> axis_from_json(const nlohmann::json& j, const std::string& flag) {
  if (j.is_null()) {
    return std::nullopt;
  }
  return make_grid_axis(flag, j.at("name").get<std::string>(), j.at("lo").get<double>(),
                        j.at("hi").get<double>(), j.at("step").get<double>());
}

nlohmann::json plant_json(const plant_models::PlantParameters& p) {
  nlohmann::json values = nlohmann::json::object();
  for (const auto* d : plant_models::parameters_of(p.kind)) {
    values[std::string(d->name)] = plant_models::get_parameter(p, *d);
  }
  return {{"kind", name_of(p.kind)}, {"preset", p.preset}, {"parameters", values}};
}

// point[,value][,scale] of a row.
std::string row_prefix(const SweepGrid& grid, std::size_t point) {
  const GridCoordinates c = grid.at(point);
  std::string s = fmt::format("{}", point);
  for (const auto& v : {c.parameter, c.scale}) {
    if (v) {
      s += fmt::format(",{:.12g}", *v);
    }
  }
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

struct Row {
  std::size_t point = 0;
  Complex pole;
};

// Reads one row of a table; throws DesignError naming the file and line.
Row parse_row(const std::string& line, std::size_t columns, const std::filesystem::path& file,
              std::size_t line_number) {
  const auto fields = split(line);
  const auto bad = [&] {
    return DesignError(fmt::format("{}:{}: malformed row '{}'", file.string(), line_number, line));
  };
  if (fields.size() != columns) {
    throw bad();
  }
  Row r;
  const auto f = fields.front();
  if (std::from_chars(f.data(), f.data() + f.size(), r.point).ptr != f.data() + f.size()) {
    throw bad();
  }
  const auto number = [&](std::string_view text) {
    const std::string s(text);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) {
      throw bad();
    }
    return v;
  };
  r.pole = {number(fields[columns - 2]), number(fields[columns - 1])};
  return r;
}

std::string describe_point(const SweepGrid& grid, std::size_t point) {
  const GridCoordinates c = grid.at(point);
  std::string s = fmt::format("point {}", point);
  if (c.parameter) {
    s += fmt::format(", {} = {:.12g}", grid.parameter->name, *c.parameter);
  }
  if (c.scale) {
    s += fmt::format(", {} x {:.12g}", grid.gain->name, *c.scale);
  }
  return s;
}

void write_description(const std::filesystem::path& csv, const SweepTableInfo& info) {
  const nlohmann::json j = {{"format", kFormat},
                            {"sweep", info.identity},
                            {"points", info.grid.size()},
                            {"poles_per_point", info.poles_per_point},
                            {"columns", sweep_columns(info.grid)},
                            {"shard",
                             {{"index", info.shard.index},
                              {"count", info.shard.count},
                              {"first_point", info.range.first},
                              {"end_point", info.range.last}}},
                            {"gains", info.gains}};
  io::write_file(description_path(csv), j.dump(2) + "\n");
}

// Pass 1 of the merge: which shard holds each point; checks headers, order and row counts.
class PointOwners {
 public:
  PointOwners(const SweepTableInfo& reference, std::vector<std::filesystem::path> files)
      : ref_(reference), files_(std::move(files)), owner_(reference.grid.size(), kNoShard) {}

  void scan(std::uint32_t shard) {
    const auto& file = files_[shard];
    std::ifstream in(file);
    std::string line;
    const std::string header = join_fields(sweep_columns(ref_.grid));
    if (!std::getline(in, line) || line != header) {
      throw DesignError(
          fmt::format("{}: the first line is not the header '{}'", file.string(), header));
    }
    const std::size_t columns = sweep_columns(ref_.grid).size();
    std::size_t current = 0, rows = 0;
    for (std::size_t n = 2; std::getline(in, line); ++n) {
      const Row r = parse_row(line, columns, file, n);
      if (rows > 0 && r.point == current) {
        ++rows;
        continue;
      }
      check_point_complete(file, current, rows);
      check_new_point(shard, r.point, rows > 0 ? std::optional(current) : std::nullopt, n);
      current = r.point;
      rows = 1;
    }
    check_point_complete(file, current, rows);
  }

  void check_all_present() const {
    std::size_t first = 0;
    while (first < owner_.size() && owner_[first] != kNoShard) {
      ++first;
    }
    if (first == owner_.size()) {
      return;
    }
    std::size_t last = first;
    while (last + 1 < owner_.size() && owner_[last + 1] == kNoShard) {
      ++last;
    }
    throw DesignError(
        fmt::format("points {} to {} of {} are in none of the shards given ({}): a "
                    "shard is missing",
                    first, last, owner_.size(), describe_point(ref_.grid, first)));
  }

  [[nodiscard]] std::uint32_t owner(std::size_t point) const { return owner_[point]; }

 private:
  void check_point_complete(const std::filesystem::path& file, std::size_t point,
                            std::size_t rows) const {
    if (rows != 0 && rows != ref_.poles_per_point) {
      throw DesignError(fmt::format("{}: point {} has {} rows, not {} (one per pole)",
                                    file.string(), point, rows, ref_.poles_per_point));
    }
  }

  void check_new_point(std::uint32_t shard, std::size_t point, std::optional<std::size_t> previous,
                       std::size_t line_number) {
    const auto& file = files_[shard];
    if (point >= owner_.size()) {
      throw DesignError(fmt::format("{}:{}: point {} is outside the grid of {} points",
                                    file.string(), line_number, point, owner_.size()));
    }
    if (previous && point < *previous) {
      throw DesignError(
          fmt::format("{}:{}: point {} after point {}: the rows must be in point order",
                      file.string(), line_number, point, *previous));
    }
    if (owner_[point] != kNoShard) {
      throw DesignError(fmt::format("{} is in two shards: {} and {}",
                                    describe_point(ref_.grid, point),
                                    files_[owner_[point]].string(), file.string()));
    }
    owner_[point] = shard;
  }

  const SweepTableInfo& ref_;
  std::vector<std::filesystem::path> files_;
  std::vector<std::uint32_t> owner_;
};

}  // namespace

std::string join_fields(const std::vector<std::string>& fields) {
  std::string out;
  for (const auto& f : fields) {
    out += out.empty() ? f : "," + f;
  }
  return out;
}

std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                             std::string_view otherwise) {
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b.at(key) != value) {
      return key;
    }
  }
  return std::string(otherwise);
}

std::filesystem::path description_path(const std::filesystem::path& csv) {
  return std::filesystem::path(csv).concat(".sweep.json");
}

nlohmann::json sweep_identity(const DesignResult& d, const SweepGrid& grid) {
  nlohmann::json poles = nlohmann::json::array();
  for (const auto& p : d.request.poles) {
    poles.push_back({p.real(), p.imag()});
  }
  return {{"plant", plant_json(d.request.plant)},
          {"structure", info(d.request.structure).name},
          {"method", name_of(d.request.method)},
          {"te", d.request.T_E},
          {"poles", poles},
          {"kw", describe(d.request.kw)},
          {"speed_model", name_of(d.speed_model)},
          {"design_model", d.request.rigid_design_model ? "rigid" : "elastic"},
          {"vary", axis_json(grid.parameter)},
          {"scale_gain", axis_json(grid.gain)}};
}

std::vector<std::string> sweep_columns(const SweepGrid& grid) {
  std::vector<std::string> c = {"point", "value"};
  if (grid.parameter && grid.gain) {
    c.emplace_back("scale");
  }
  c.emplace_back("re");
  c.emplace_back("im");
  return c;
}

SweepTableWriter::SweepTableWriter(const std::filesystem::path& csv, const SweepGrid& grid)
    : grid_(grid), out_(csv) {
  out_.write(join_fields(sweep_columns(grid)) + "\n");
}

void SweepTableWriter::add(std::size_t point, const Roots& poles) {
  const std::string prefix = row_prefix(grid_, point);
  for (const auto& p : poles) {
    out_.write(prefix + fmt::format(",{:.9g},{:.9g}\n", p.real(), p.imag()));
  }
}

void SweepTableWriter::finish(const SweepTableInfo& info) {
  out_.close();
  write_description(out_.path(), info);
}

SweepTableInfo read_description(const std::filesystem::path& csv) {
  const auto path = description_path(csv);
  std::ifstream in(path);
  if (!in || std::filesystem::is_directory(path)) {
    throw DesignError(
        fmt::format("{}: no sweep description {} beside it (slimo sweep --out writes "
                    "both)",
                    csv.string(), path.string()));
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format") != kFormat) {
      throw DesignError(fmt::format("format '{}', not '{}'", j.at("format").dump(), kFormat));
    }
    SweepTableInfo info;
    info.identity = j.at("sweep");
    info.gains = j.at("gains");
    info.grid.parameter = axis_from_json(info.identity.at("vary"), "--vary");
    info.grid.gain = axis_from_json(info.identity.at("scale_gain"), "--scale-gain");
    info.poles_per_point = j.at("poles_per_point").get<std::size_t>();
    info.shard = {j.at("shard").at("index").get<std::size_t>(),
                  j.at("shard").at("count").get<std::size_t>()};
    info.range = {j.at("shard").at("first_point").get<std::size_t>(),
                  j.at("shard").at("end_point").get<std::size_t>()};
    return info;
  } catch (const std::exception& e) {
    throw DesignError(fmt::format("{}: malformed sweep description: {}", path.string(), e.what()));
  }
}

SweepSummary merge_sweep_tables(const std::vector<std::filesystem::path>& shards,
                                const std::filesystem::path& out) {
  if (shards.empty()) {
    throw DesignError("--merge needs the shard tables to join");
  }
  SweepTableInfo merged = read_description(shards.front());
  for (const auto& file : shards) {
    const SweepTableInfo info = read_description(file);
    if (info.identity != merged.identity || info.poles_per_point != merged.poles_per_point) {
      throw DesignError(fmt::format(
          "{} and {} are not shards of one sweep ('{}' differs)", shards.front().string(),
          file.string(), first_difference(merged.identity, info.identity, "poles_per_point")));
    }
  }
  PointOwners owners(merged, shards);
  for (std::uint32_t s = 0; s < shards.size(); ++s) {
    owners.scan(s);
  }
  owners.check_all_present();

  std::vector<std::ifstream> in;
  std::string line;
  for (const auto& file : shards) {
    std::getline(in.emplace_back(file), line);  // the header, checked by the scan
  }
  merged.shard = {};
  merged.range = {0, merged.grid.size()};
  SweepTableWriter writer(out, merged.grid);
  SweepSummary summary;
  const std::size_t columns = sweep_columns(merged.grid).size();
  Roots poles(merged.poles_per_point);
  for (std::size_t p = 0; p < merged.grid.size(); ++p) {
    for (auto& pole : poles) {
      std::getline(in[owners.owner(p)], line);
      pole = parse_row(line, columns, shards[owners.owner(p)], 0).pole;
    }
    writer.add(p, poles);
    summary.add(p, poles);
  }
  writer.finish(merged);
  return summary;
}

}  // namespace slimo::design
