// Real polynomials with ascending coefficients: p(s) = p[0] + p[1] s + ... + p[n] s^n.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace slimo::design {

using Complex = std::complex<double>;
using Roots = std::vector<Complex>;

// Monic polynomial with the given roots; complex roots must come with their conjugates
// (Vieta's relations, thesis 1.5.3).
[[nodiscard]] Eigen::VectorXd polynomial_from_roots(const Roots& roots);

// Roots of a polynomial (eigenvalues of its companion matrix), sorted by real part then
// imaginary part; conjugate pairs are made exactly conjugate.
[[nodiscard]] Roots polynomial_roots(const Eigen::VectorXd& p);

// Sorts roots by real part, then imaginary part (for stable reports and comparisons).
void sort_roots(Roots& roots);

// Eigenvalues of a real square matrix, sorted.
[[nodiscard]] Roots eigenvalues(const Eigen::MatrixXd& m);

// "-53.33", "-80 + 80j" style text of one pole.
[[nodiscard]] std::string format_pole(const Complex& p);

}  // namespace slimo::design
