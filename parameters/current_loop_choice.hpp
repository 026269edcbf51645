// The current loop a hybrid run emulates ([run] current_loop, --current-loop), and the checks
// of the digital loop's ADC ([run] adc_bits, adc_full_scale, adc_delay):
//
//   "analog"      the mode's emulated analog loop (the comparator of hybrid-real, the PWM of
//                 hybrid-pwm, the ideal loop of hybrid-ideal)
//   "digital:FS"  the fully digital sliding mode, the current sampled at FS Hz
//                 (sil/hysteresis_current_loop.hpp), in place of hybrid-real's comparator
//   "digital-pwm:FS"  the same law selecting the duty of a fixed-frequency PWM whose
//                 updates come at FS Hz (the carrier at FS/2, one sample a period)
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace slimo::parameters {

// The sampling rates a digital loop may have [Hz]: from a rate far below the analog loop's
// switching up to one a sample every half microsecond.
inline constexpr double kMinCurrentSampleRate = 100.0;
inline constexpr double kMaxCurrentSampleRate = 2e6;
inline constexpr int kMinAdcBits = 4;
inline constexpr int kMaxAdcBits = 24;
inline constexpr double kMaxAdcFullScale = 1000.0;  // per-unit current

struct CurrentLoopChoice {
  std::optional<double> digital_rate;  // Hz; none: the analog loop
  bool pwm = false;                    // digital-pwm: the law selects a fixed-frequency duty
};

// What `text` names, or the reason it names nothing.
[[nodiscard]] std::variant<CurrentLoopChoice, std::string> parse_current_loop(
    std::string_view text);

// A digital loop's ADC: `bits` over +-`full_scale` (per-unit current), `delay` (s) from the
// sample to the bridge, sampled at `rate` (Hz), in a loop whose law must still see
// s <= -Delta_sh at the current limit: it reads up to `needed` = i_max + Delta_sh / k_i (5.6).
struct AdcSettings {
  int bits = 0;
  double full_scale = 0.0, delay = 0.0, rate = 0.0, needed = 0.0;
};
// How a message names each value (a flag with its value, a file's key, a campaign's name).
struct AdcNames {
  std::string bits, full_scale, delay;
};
// The largest current the ADC reads: its largest code, 2^(bits-1) - 1 steps.
[[nodiscard]] double adc_largest_reading(int bits, double full_scale);
// Why the ADC cannot serve the loop; none if it can.
[[nodiscard]] std::optional<std::string> adc_settings_error(const AdcSettings& adc,
                                                            const AdcNames& names);

}  // namespace slimo::parameters
