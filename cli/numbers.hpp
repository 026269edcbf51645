// Numbers on the command line: one conversion and one refusal for every flag, whether CLI11
// converts the flag (--te, --duration, ...) or a flag's own syntax holds numbers (--set
// NAME=VALUE, --vary NAME=LO:HI:STEP, --kw zi:P, --poles a+bj, ...).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <CLI/CLI.hpp>

#include "plant_models/finite_number.hpp"

namespace slimo::cli {

// The whole text as a finite number, as std::from_chars reads it: no sign '+', no blanks, no
// trailing characters, no nan or inf; nothing otherwise (the one reading, shared with the
// values with units of plant_models/per_unit_bases).
using plant_models::finite_number;

// The number, or std::runtime_error "WHAT: 'TEXT' is not a finite number" (what: the flag and
// the part of its value, "--set T_m", "--vary T_L HI").
[[nodiscard]] double parse_number(std::string_view text, std::string_view what);

// NAME=VALUE (one --set, one item of --gains) as the pair; throws std::runtime_error
// "FLAG 'TEXT': write FORM" for a missing name or '=', and parse_number's refusal naming
// "FLAG NAME" for the value.
[[nodiscard]] std::pair<std::string, double> parse_assignment(std::string_view text,
                                                              std::string_view flag,
                                                              std::string_view form);

// For the flags CLI11 converts to double: refuses what parse_number refuses, with the same
// text after the flag's name (CLI11 writes "--te: 'nan' is not a finite number").
[[nodiscard]] CLI::Validator finite_number_check();

// finite_number_check(), and lo <= value <= hi: "'TEXT' is not from LO to HI; ADVICE" (our
// own words: CLI11's Range prints its bounds with every digit of a double).
[[nodiscard]] CLI::Validator bounded_number_check(double lo, double hi, const std::string& advice);

// bounded_number_check(0, hi, advice) that also refuses 0: "'TEXT': WHAT must be > 0 EXAMPLE".
[[nodiscard]] CLI::Validator positive_number_check(double hi, const std::string& advice,
                                                   const std::string& what,
                                                   const std::string& example);

}  // namespace slimo::cli
