# Robustness campaigns: many SIL runs of one controller on perturbed plants (grids and
# draws), on every core, in shards for a cluster; the table, its merge, the summary, figures.
add_library(slimo_campaign
  campaign_plan.cpp
  perturbed_run.cpp
  campaign_summary.cpp
  campaign_table.cpp
  campaign_runner.cpp
  campaign_plot.cpp)
target_include_directories(slimo_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_campaign PUBLIC slimo_sil slimo_design slimo_parameters
                                            nlohmann_json::nlohmann_json
                                     PRIVATE fmt::fmt-header-only slimo_plot slimo_io slimo_warnings)
