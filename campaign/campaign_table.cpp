#include "campaign/campaign_table.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "design/sweep_table.hpp"
#include "plant_models/finite_number.hpp"

namespace slimo::campaign {

namespace {

constexpr std::string_view kFormat = "slimo campaign 1";

// A JSON number of a result as a field: whole numbers as they are, others to 9 digits.
std::string field(const nlohmann::json& v) {
  if (v.is_number_integer()) {
    return v.dump();
  }
  return v.is_number() ? fmt::format("{:.9g}", v.get<double>()) : std::string();
}

std::string quoted(const std::string& text) {
  if (text.empty()) {
    return text;
  }
  std::string out = "\"";
  for (const char c : text) {
    out += c == '"' ? std::string("\"\"") : c == '\n' ? std::string(" ") : std::string(1, c);
  }
  return out + "\"";
}

std::string unquoted(std::string_view text) {
  if (text.size() < 2 || text.front() != '"' || text.back() != '"') {
    return std::string(text);
  }
  std::string out;
  for (std::size_t i = 1; i + 1 < text.size(); ++i) {
    out += text[i];
    if (text[i] == '"') {
      ++i;  // a doubled quote
    }
  }
  return out;
}

nlohmann::json draw_json(const Draw& d) {
  return {{"name", d.name}, {"distribution", distribution_name(d.kind)}, {"a", d.a}, {"b", d.b}};
}

CampaignPlan plan_from_json(const nlohmann::json& j) {
  CampaignPlan plan;
  for (const auto& a : j.at("vary")) {
    plan.grid.push_back(design::make_grid_axis("--vary", a.at("name").get<std::string>(),
                                               a.at("lo").get<double>(), a.at("hi").get<double>(),
                                               a.at("step").get<double>()));
  }
  for (const auto& d : j.at("draw")) {
    plan.draws.push_back(
        // Through the flag's parser: a description read back gets the checks --draw gets.
        parse_draw(fmt::format("{}={}:{:.17g}:{:.17g}", d.at("name").get<std::string>(),
                               d.at("distribution").get<std::string>(), d.at("a").get<double>(),
                               d.at("b").get<double>())));
  }
  plan.samples = j.at("samples").get<std::size_t>();
  plan.seed = j.at("seed").get<std::uint64_t>();
  return plan;
}

void write_description(const std::filesystem::path& csv, const CampaignTableInfo& info) {
  const nlohmann::json j = {{"format", kFormat},
                            {"campaign", info.identity},
                            {"runs", info.plan.runs()},
                            {"columns", table_columns(info)},
                            {"shard",
                             {{"index", info.shard.index},
                              {"count", info.shard.count},
                              {"first_run", info.range.first},
                              {"end_run", info.range.last}}},
                            {"timing", info.timing}};
  io::write_file(description_path(csv), j.dump(2) + "\n");
}

// A shard's rows: each checked, in run order from its first run to its last.
void copy_rows(const std::filesystem::path& file, const CampaignTableInfo& info,
               CampaignTableWriter& out, CampaignSummary& summary) {
  std::ifstream in(file);
  std::string line;
  const std::string header = design::join_fields(table_columns(info));
  if (!std::getline(in, line) || line != header) {
    throw std::runtime_error(
        fmt::format("{}: the first line is not the header '{}'", file.string(), header));
  }
  std::size_t expected = info.range.first;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    const CampaignRow row = parse_row(line, info, file, n);
    if (row.run != expected) {
      throw std::runtime_error(fmt::format(
          "{}:{}: run {} where run {} was due: its description holds runs {} to {} in order",
          file.string(), n, row.run, expected, info.range.first, info.range.last - 1));
    }
    out.add(line);
    summary.add(row);
    ++expected;
  }
  if (expected != info.range.last) {
    throw std::runtime_error(fmt::format(
        "{}: ends after run {}, but its description holds runs {} to {} (a shard cut short?)",
        file.string(), static_cast<long long>(expected) - 1, info.range.first,
        info.range.last - 1));
  }
}

}  // namespace

const std::vector<std::string>& metric_keys() {
  static const std::vector<std::string> keys = {"in_position_time_s",
                                                "time_optimal_ratio",
                                                "time_optimal_bound_s",
                                                "settling_time_s",
                                                "rise_time_s",
                                                "overshoot_pct",
                                                "overshoot_counts",
                                                "current_limit_reversals",
                                                "load_stick_slip_transitions",
                                                "peak_current",
                                                "peak_speed",
                                                "final_error",
                                                "final_error_rms",
                                                "t_hg_s",
                                                "max_switching_hz",
                                                "current_ripple",
                                                "torque_step_peak_deviation"};
  return keys;
}

std::filesystem::path description_path(const std::filesystem::path& csv) {
  return std::filesystem::path(csv).concat(".campaign.json");
}

nlohmann::json plan_json(const CampaignPlan& plan) {
  nlohmann::json vary = nlohmann::json::array(), draw = nlohmann::json::array();
  for (const auto& a : plan.grid) {
    vary.push_back({{"name", a.name}, {"lo", a.lo}, {"hi", a.hi}, {"step", a.step}});
  }
  for (const auto& d : plan.draws) {
    draw.push_back(draw_json(d));
  }
  return {{"vary", vary}, {"draw", draw}, {"samples", plan.samples}, {"seed", plan.seed}};
}

std::vector<std::string> table_columns(const CampaignTableInfo& info) {
  std::vector<std::string> c = {"run"};
  for (const auto& n : info.plan.names()) {
    c.push_back(n);
  }
  c.emplace_back("outcome");
  c.emplace_back("fault");
  c.insert(c.end(), info.metrics.begin(), info.metrics.end());
  c.emplace_back("reason");
  return c;
}

std::string format_row(std::size_t run, const std::vector<double>& values,
                       const RunOutcome& outcome, const std::vector<std::string>& metrics) {
  std::string row = fmt::format("{}", run);
  for (const double v : values) {
    row += fmt::format(",{:.12g}", v);
  }
  std::string fault;
  if (outcome.result.is_object() && !outcome.result["faults"].empty()) {
    fault = outcome.result["faults"][0]["name"].get<std::string>();
  }
  row += "," + outcome.outcome + "," + fault;
  for (const auto& m : metrics) {
    row += ",";
    if (outcome.result.is_object() && outcome.result.contains(m)) {
      row += field(outcome.result[m]);
    }
  }
  return row + "," + quoted(outcome.reason);
}

CampaignRow parse_row(const std::string& line, const CampaignTableInfo& info,
                      const std::filesystem::path& file, std::size_t line_number) {
  const std::size_t names = info.plan.names().size();
  const std::size_t before_reason = 1 + names + 2 + info.metrics.size();
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (std::size_t k = 0; k < before_reason; ++k) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string::npos) {
      throw std::runtime_error(fmt::format("{}:{}: a row of {} columns, not {}", file.string(),
                                           line_number, k + 1, before_reason + 1));
    }
    fields.emplace_back(line.data() + start, comma - start);
    start = comma + 1;
  }
  const auto bad = [&](std::string_view what) {
    return std::runtime_error(
        fmt::format("{}:{}: malformed row ({}): '{}'", file.string(), line_number, what, line));
  };
  CampaignRow row;
  const auto f = fields[0];
  if (std::from_chars(f.data(), f.data() + f.size(), row.run).ptr != f.data() + f.size() ||
      f.empty()) {
    throw bad("run");
  }
  for (std::size_t i = 0; i < names; ++i) {
    const auto v = plant_models::finite_number(fields[1 + i]);
    if (!v) {
      throw bad("a value");
    }
    row.values.push_back(*v);
  }
  row.outcome = std::string(fields[1 + names]);
  if (std::ranges::none_of(kOutcomes, [&](const char* o) { return row.outcome == o; })) {
    throw bad("outcome");
  }
  row.fault = std::string(fields[2 + names]);
  for (std::size_t m = 0; m < info.metrics.size(); ++m) {
    const auto text = fields[3 + names + m];
    if (text.empty()) {
      row.metrics.emplace_back();
      continue;
    }
    const auto v = plant_models::finite_number(text);
    if (!v) {
      throw bad(info.metrics[m]);
    }
    row.metrics.emplace_back(*v);
  }
  row.reason = unquoted(std::string_view(line).substr(start));
  return row;
}

CampaignTableWriter::CampaignTableWriter(const std::filesystem::path& csv,
                                         const CampaignTableInfo& info)
    : out_(csv) {
  out_.write(design::join_fields(table_columns(info)) + "\n");
}

void CampaignTableWriter::add(const std::string& row) {
  out_.write(row);
  out_.write("\n");
}

void CampaignTableWriter::finish(const CampaignTableInfo& info) {
  out_.close();
  write_description(out_.path(), info);
}

CampaignTableInfo read_description(const std::filesystem::path& csv) {
  const auto path = description_path(csv);
  std::ifstream in(path);
  if (!in || std::filesystem::is_directory(path)) {
    throw std::runtime_error(
        fmt::format("{}: no campaign description {} beside it (slimo campaign --out writes both)",
                    csv.string(), path.string()));
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format") != kFormat) {
      throw std::runtime_error(fmt::format("format {}, not '{}'", j.at("format").dump(), kFormat));
    }
    CampaignTableInfo info;
    info.identity = j.at("campaign");
    info.plan = plan_from_json(info.identity.at("plan"));
    info.metrics = info.identity.at("metrics").get<std::vector<std::string>>();
    const auto& shard = j.at("shard");
    info.shard = {shard.at("index").get<std::size_t>(), shard.at("count").get<std::size_t>()};
    info.range = {shard.at("first_run").get<std::size_t>(), shard.at("end_run").get<std::size_t>()};
    info.timing = j.at("timing");
    if (info.range.first > info.range.last || info.range.last > info.plan.runs()) {
      throw std::runtime_error("its runs are outside the campaign");
    }
    return info;
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("{}: not a campaign description: {}", path.string(), e.what()));
  }
}

CampaignTableInfo merge_campaign_tables(const std::vector<std::filesystem::path>& shards,
                                        const std::filesystem::path& out,
                                        CampaignSummary& summary) {
  std::vector<CampaignTableInfo> infos;
  for (const auto& s : shards) {
    infos.push_back(read_description(s));
    if (infos.back().identity != infos.front().identity) {
      throw std::runtime_error(fmt::format(
          "{} and {} are shards of different campaigns (their '{}' differ)",
          shards.front().string(), s.string(),
          design::first_difference(infos.front().identity, infos.back().identity, "columns")));
    }
  }
  std::vector<std::size_t> order(shards.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  std::ranges::sort(order, [&](std::size_t a, std::size_t b) {
    return infos[a].range.first < infos[b].range.first;
  });
  std::size_t next = 0;
  for (const std::size_t i : order) {
    if (infos[i].range.size() == 0) {
      continue;
    }
    if (infos[i].range.first < next) {
      throw std::runtime_error(fmt::format("run {} is in two shards: {} holds runs {} to {}",
                                           infos[i].range.first, shards[i].string(),
                                           infos[i].range.first, infos[i].range.last - 1));
    }
    if (infos[i].range.first > next) {
      throw std::runtime_error(
          fmt::format("runs {} to {} of {} are in none of the shards given: a shard is missing",
                      next, infos[i].range.first - 1, infos[i].plan.runs()));
    }
    next = infos[i].range.last;
  }
  CampaignTableInfo merged = infos.front();
  if (next != merged.plan.runs()) {
    throw std::runtime_error(
        fmt::format("runs {} to {} of {} are in none of the shards given: a shard is missing", next,
                    merged.plan.runs() - 1, merged.plan.runs()));
  }
  merged.shard = {};
  merged.range = {0, merged.plan.runs()};
  double wall = 0.0;
  for (const auto& info : infos) {
    wall += info.timing.value("wall_seconds", 0.0);
  }
  merged.timing = {{"shards", shards.size()}, {"shards_wall_seconds", wall}};
  CampaignTableWriter writer(out, merged);
  for (const std::size_t i : order) {
    copy_rows(shards[i], infos[i], writer, summary);
  }
  writer.finish(merged);
  return merged;
}

}  // namespace slimo::campaign
