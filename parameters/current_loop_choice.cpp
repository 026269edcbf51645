#include "parameters/current_loop_choice.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include <fmt/format.h>

namespace slimo::parameters {

namespace {

constexpr std::string_view kDigital = "digital:";
constexpr std::string_view kDigitalPwm = "digital-pwm:";

std::string usage() {
  return fmt::format(
      "use \"analog\" (the mode's analog loop), \"digital:FS\" (the current sampled at FS Hz, "
      "{:g} to {:g}, such as digital:40000) or \"digital-pwm:FS\" (the same law selecting a "
      "fixed-frequency PWM's duty, its updates at FS Hz)",
      kMinCurrentSampleRate, kMaxCurrentSampleRate);
}

}  // namespace

std::variant<CurrentLoopChoice, std::string> parse_current_loop(std::string_view text) {
  if (text == "analog") {
    return CurrentLoopChoice{};
  }
  const bool pwm = text.starts_with(kDigitalPwm);
  if (!pwm && !text.starts_with(kDigital)) {
    return fmt::format("unknown current loop \"{}\": {}", text, usage());
  }
  const std::string_view number = text.substr(pwm ? kDigitalPwm.size() : kDigital.size());
  double rate = 0.0;
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), rate);
  if (error != std::errc{} || end != number.data() + number.size() || number.empty()) {
    return fmt::format("\"{}\": the sampling rate is not a number; {}", text, usage());
  }
  if (!(rate >= kMinCurrentSampleRate && rate <= kMaxCurrentSampleRate)) {
    return fmt::format("\"{}\": the sampling rate is out of range; {}", text, usage());
  }
  return CurrentLoopChoice{rate, pwm};
}

double adc_largest_reading(int bits, double full_scale) {
  return full_scale * (1.0 - std::ldexp(1.0, 1 - bits));
}

std::optional<std::string> adc_settings_error(const AdcSettings& adc, const AdcNames& names) {
  if (adc.bits < kMinAdcBits || adc.bits > kMaxAdcBits) {
    return fmt::format("{}: the ADC has {} to {} bits", names.bits, kMinAdcBits, kMaxAdcBits);
  }
  if (!(adc.full_scale > 0.0 && adc.full_scale <= kMaxAdcFullScale)) {
    return fmt::format(
        "{}: the ADC's full scale is the current at its largest code, per-unit, > 0 and at "
        "most {:g}",
        names.full_scale, kMaxAdcFullScale);
  }
  if (!(adc.delay >= 0.0 && adc.delay < 1.0 / adc.rate)) {
    return fmt::format(
        "{}: the ADC's delay (conversion and interrupt, the sample to the bridge's new state) "
        "must be in [0, 1/FS = {:.6g} s): give a shorter delay or a lower rate",
        names.delay, 1.0 / adc.rate);
  }
  const double readable = adc_largest_reading(adc.bits, adc.full_scale);
  if (readable < adc.needed) {
    return fmt::format(
        "{}: the ADC reads at most {:.6g}, below i_max + Delta_sh / k_i = {:.6g}: the digital "
        "loop could not hold the current limit; raise the full scale",
        names.full_scale, readable, adc.needed);
  }
  return std::nullopt;
}

}  // namespace slimo::parameters
