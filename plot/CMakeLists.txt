# gnuplot figures (header only): the SIL's traces and the sweeps' root loci.
add_library(slimo_plot INTERFACE)
target_include_directories(slimo_plot INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_plot INTERFACE fmt::fmt-header-only slimo_io)
