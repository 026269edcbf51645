// Running gnuplot for the figures of the tools (SIL traces, sweep root loci): the output
// files a --plot FILE names, gnuplot's quoting and the call itself.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "io/output_paths.hpp"

namespace slimo::plot {

// A path as a gnuplot string literal: single quotes, a quote doubled.
inline std::string quote(const std::filesystem::path& p) {
  std::string out = "'";
  for (const char c : p.string()) {
    out += c == '\'' ? std::string("''") : std::string(1, c);
  }
  return out + "'";
}

// A figure in one format: "png", "svg" or "pdf", and the file.
struct FigureOutput {
  std::string format;
  std::filesystem::path file;
};

// FILE.png, FILE.svg or FILE.pdf is rendered as named, in that format; FILE without an
// extension gives FILE.png and FILE.svg. Any other extension is refused (std::invalid_argument
// naming `flag` and the formats), never rendered in a format the name does not say.
inline std::vector<FigureOutput> outputs_for(const std::filesystem::path& path,
                                             std::string_view flag = "--plot") {
  const std::string ext = path.extension().string();
  if (ext == ".png" || ext == ".svg" || ext == ".pdf") {
    return {{ext.substr(1), path}};
  }
  if (!ext.empty()) {
    throw std::invalid_argument(fmt::format(
        "{} {}: gnuplot figures are .png, .svg or .pdf, not {} (a name without an extension "
        "gives both .png and .svg)",
        flag, path.string(), ext));
  }
  return {{"png", std::filesystem::path(path).concat(".png")},
          {"svg", std::filesystem::path(path).concat(".svg")}};
}

// The gnuplot script that renders `file` (one of outputs_for): beside it, FILE.gp.
inline std::filesystem::path script_for(const std::filesystem::path& file) {
  std::filesystem::path script = file;
  return script.replace_extension(".gp");
}

// Every file --plot FILE writes: each figure and its script (FILE.png and FILE.svg share
// FILE.gp), named for the checks that no two outputs of a run share a path.
inline std::vector<io::NamedPath> figure_files(const std::filesystem::path& path) {
  std::vector<io::NamedPath> files;
  for (const auto& [format, file] : outputs_for(path)) {
    files.push_back({"--plot", file});
    const std::filesystem::path script = script_for(file);
    if (std::ranges::none_of(files, [&](const auto& f) { return f.path == script; })) {
      files.push_back({"--plot's script", script});
    }
  }
  return files;
}

// The terminal line for a format, size in pixels (a PDF page of the same size at 72 points an
// inch, so that its text has the proportions of the PNG's).
inline std::string terminal(const std::string& format, int width, int height) {
  if (format == "png") {
    return fmt::format("set terminal pngcairo size {},{} font ',9'\n", width, height);
  }
  if (format == "pdf") {
    return fmt::format("set terminal pdfcairo size {:.3f}in,{:.3f}in font ',9'\n", width / 72.0,
                       height / 72.0);
  }
  return fmt::format("set terminal svg size {},{} font 'sans,9'\n", width, height);
}

// Runs gnuplot on a script; throws std::runtime_error naming the script when it fails. What
// gnuplot says (a warning) goes to stderr: stdout is the command's result (its JSON).
inline void run(const std::filesystem::path& script) {
  const std::string command = "gnuplot " + quote(script) + " 1>&2";
  if (std::system(command.c_str()) != 0) {
    throw std::runtime_error(fmt::format("gnuplot failed on {}", script.string()));
  }
}

}  // namespace slimo::plot
