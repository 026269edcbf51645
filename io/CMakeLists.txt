# Checked host output: every file slimo writes goes through io::OutputFile.
add_library(slimo_io STATIC output_file.cpp output_paths.cpp)
target_include_directories(slimo_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slimo_io PRIVATE slimo_warnings)
