// Running gnuplot for the figures of the tools (SIL traces, sweep root loci): the output
// files a --plot FILE names, gnuplot's quoting and the call itself.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace slimo::plot {

// A path as a gnuplot string literal: single quotes, a quote doubled.
inline std::string quote(const std::filesystem::path& p) {
  std::string out = "'";
  for (const char c : p.string()) {
    out += c == '\'' ? std::string("''") : std::string(1, c);
  }
  return out + "'";
}

// FILE.png or FILE.svg is rendered as named; any other name gives FILE.png and FILE.svg.
// Each entry: the format ("png" or "svg") and the file.
inline std::vector<std::pair<std::string, std::filesystem::path>> outputs_for(
    const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".png" || ext == ".svg") {
    return {{ext.substr(1), path}};
  }
  return {{"png", std::filesystem::path(path).concat(".png")},
          {"svg", std::filesystem::path(path).concat(".svg")}};
}

// The gnuplot script that renders `file` (one of outputs_for): beside it, FILE.gp.
inline std::filesystem::path script_for(const std::filesystem::path& file) {
  std::filesystem::path script = file;
  return script.replace_extension(".gp");
}

// The terminal line for a format, size in pixels.
inline std::string terminal(const std::string& format, int width, int height) {
  return format == "png"
             ? fmt::format("set terminal pngcairo size {},{} font ',9'\n", width, height)
             : fmt::format("set terminal svg size {},{} font 'sans,9'\n", width, height);
}

// Runs gnuplot on a script; throws std::runtime_error naming the script when it fails.
inline void run(const std::filesystem::path& script) {
  const std::string command = "gnuplot " + quote(script) + " 2>&1";
  if (std::system(command.c_str()) != 0) {
    throw std::runtime_error(fmt::format("gnuplot failed on {}", script.string()));
  }
}

}  // namespace slimo::plot
