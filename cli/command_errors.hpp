// Every command fails the same way: one line "slimo NAME: error: reason" on stderr and exit
// status 2, whatever the exception (a bad flag value, file, design or bus).
#pragma once

#include <exception>
#include <iostream>
#include <string_view>

namespace slimo::cli {

// Runs body (returning the exit status) and turns an exception into that line and 2.
template <typename Body>
int report_errors(std::string_view command, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << "slimo " << command << ": error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace slimo::cli
