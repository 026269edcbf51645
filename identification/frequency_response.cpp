#include "identification/frequency_response.hpp"

#include <cmath>
#include <complex>
#include <numbers>

namespace slimo::identification {

namespace {

using Complex = std::complex<double>;

// The segment's samples less their least-squares line (the positions' drift, the current's
// mean), Hann-windowed.
std::vector<double> prepared(const std::vector<double>& x, std::size_t first, std::size_t length) {
  double mean_t = 0.0, mean_x = 0.0;
  for (std::size_t k = 0; k < length; ++k) {
    mean_t += static_cast<double>(k) / static_cast<double>(length);
    mean_x += x[first + k] / static_cast<double>(length);
  }
  double stt = 0.0, stx = 0.0;
  for (std::size_t k = 0; k < length; ++k) {
    const double t = static_cast<double>(k) - mean_t;
    stt += t * t;
    stx += t * (x[first + k] - mean_x);
  }
  const double slope = stx / stt;
  std::vector<double> out(length);
  for (std::size_t k = 0; k < length; ++k) {
    const double window = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(k) /
                                               static_cast<double>(length));
    out[k] = window * (x[first + k] - mean_x - slope * (static_cast<double>(k) - mean_t));
  }
  return out;
}

// The discrete Fourier transform's bins 1 .. length / 2.
std::vector<Complex> spectrum(const std::vector<double>& x) {
  const std::size_t length = x.size();
  std::vector<Complex> out(length / 2);
  for (std::size_t b = 1; b <= length / 2; ++b) {
    Complex sum = 0.0;
    const double w = -2.0 * std::numbers::pi * static_cast<double>(b) / static_cast<double>(length);
    for (std::size_t k = 0; k < length; ++k) {
      sum += x[k] * std::polar(1.0, w * static_cast<double>(k));
    }
    out[b - 1] = sum;
  }
  return out;
}

struct Estimate {
  std::vector<Complex> cross;  // sum of Y U*
  std::vector<double> power;   // sum of |U|^2
};

void add(Estimate& e, const std::vector<Complex>& U, const std::vector<Complex>& Y) {
  for (std::size_t b = 0; b < U.size(); ++b) {
    e.cross[b] += Y[b] * std::conj(U[b]);
    e.power[b] += std::norm(U[b]);
  }
}

// Phase in degrees, each bin brought within 180 degrees of the one below.
std::vector<double> unwrapped(const std::vector<Complex>& H) {
  std::vector<double> out(H.size());
  double previous = 0.0;
  for (std::size_t b = 0; b < H.size(); ++b) {
    double p = std::arg(H[b]) * 180.0 / std::numbers::pi;
    if (b > 0) {
      p += 360.0 * std::round((previous - p) / 360.0);
    }
    out[b] = p;
    previous = p;
  }
  return out;
}

}  // namespace

std::vector<FrequencyPoint> compare_responses(const std::vector<double>& input,
                                              const std::vector<double>& measured,
                                              const std::vector<double>& model, double T_E) {
  std::size_t length = 256;  // 0.64 s at T_E = 2.5 ms: bins 1.6 Hz apart
  while (length > 32 && 4 * length > 2 * input.size()) {
    length /= 2;
  }
  if (input.size() < 64) {
    return {};
  }
  Estimate of_measured{std::vector<Complex>(length / 2), std::vector<double>(length / 2)};
  Estimate of_model = of_measured;
  for (std::size_t first = 0; first + length <= input.size(); first += length / 2) {
    const std::vector<Complex> U = spectrum(prepared(input, first, length));
    add(of_measured, U, spectrum(prepared(measured, first, length)));
    add(of_model, U, spectrum(prepared(model, first, length)));
  }
  std::vector<Complex> H_measured(length / 2), H_model(length / 2);
  for (std::size_t b = 0; b < length / 2; ++b) {
    H_measured[b] = of_measured.cross[b] / of_measured.power[b];
    H_model[b] = of_model.cross[b] / of_model.power[b];
  }
  const std::vector<double> phase_measured = unwrapped(H_measured);
  const std::vector<double> phase_model = unwrapped(H_model);
  std::vector<FrequencyPoint> out(length / 2);
  for (std::size_t b = 0; b < length / 2; ++b) {
    out[b] = {static_cast<double>(b + 1) / (static_cast<double>(length) * T_E),
              std::abs(H_measured[b]), phase_measured[b], std::abs(H_model[b]), phase_model[b]};
  }
  return out;
}

}  // namespace slimo::identification
