#include "design/polynomial.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "design/design_error.hpp"

namespace slimo::design {

Eigen::VectorXd polynomial_from_roots(const Roots& roots) {
  // Multiply (s - r) factors in complex arithmetic, then keep the real part: exact for
  // conjugate-closed root sets up to rounding.
  std::vector<Complex> c{Complex(1.0)};
  for (const Complex& r : roots) {
    std::vector<Complex> next(c.size() + 1, Complex(0.0));
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= r * c[i];
    }
    c = std::move(next);
  }
  Eigen::VectorXd p(static_cast<Eigen::Index>(c.size()));
  for (std::size_t i = 0; i < c.size(); ++i) {
    p(static_cast<Eigen::Index>(i)) = c[i].real();
  }
  return p;
}

void sort_roots(Roots& roots) {
  std::sort(roots.begin(), roots.end(), [](const Complex& a, const Complex& b) {
    if (a.real() != b.real()) {
      return a.real() < b.real();
    }
    return a.imag() < b.imag();
  });
}

namespace {

// Pairs eigenvalues that are conjugate up to rounding so that reports show exact pairs.
void symmetrize(Roots& roots) {
  for (auto& r : roots) {
    if (std::abs(r.imag()) <= 1e-12 * std::max(1.0, std::abs(r))) {
      r = Complex(r.real(), 0.0);
    }
  }
  sort_roots(roots);
}

}  // namespace

Roots eigenvalues(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) {
    return {};
  }
  Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
  if (solver.info() != Eigen::Success) {
    throw DesignError("the eigenvalue computation did not converge");
  }
  const Eigen::VectorXcd& ev = solver.eigenvalues();
  Roots roots(ev.data(), ev.data() + ev.size());
  symmetrize(roots);
  return roots;
}

Roots polynomial_roots(const Eigen::VectorXd& p) {
  const Eigen::Index n = p.size() - 1;
  if (n <= 0) {
    return {};
  }
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    companion(0, i) = -p(n - 1 - i) / p(n);
  }
  for (Eigen::Index i = 1; i < n; ++i) {
    companion(i, i - 1) = 1.0;
  }
  return eigenvalues(companion);
}

std::string format_pole(const Complex& p) {
  if (p.imag() == 0.0) {
    return fmt::format("{:.6g}", p.real());
  }
  return fmt::format("{:.6g} {} j{:.6g}", p.real(), p.imag() < 0 ? '-' : '+', std::abs(p.imag()));
}

}  // namespace slimo::design
