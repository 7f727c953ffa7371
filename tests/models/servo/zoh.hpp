#pragma once
// Exact zero-order-hold discretisation of a linear time-invariant system x' = A x + B u:
// x[k+1] = Ad x[k] + Bd u[k], Ad = e^{A dt}, Bd = ∫0^dt e^{A s} ds B, both read off one matrix
// exponential of the augmented matrix [[A, B], [0, 0]]·dt (Van Loan 1978). Eigen's scaling-and-squaring
// Padé exponential copes with the stiff electrical pole of the servo models (|λ|·dt up to ~10^3).
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace pointing::models {

template <int N, int M>
struct DiscreteLti {
  Eigen::Matrix<double, N, N> ad;
  Eigen::Matrix<double, N, M> bd;
};

template <int N, int M>
DiscreteLti<N, M> discretise_zoh(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, M>& b,
                                 double dt_s) {
  Eigen::Matrix<double, N + M, N + M> aug = Eigen::Matrix<double, N + M, N + M>::Zero();
  aug.template topLeftCorner<N, N>() = a * dt_s;
  aug.template topRightCorner<N, M>() = b * dt_s;
  const Eigen::Matrix<double, N + M, N + M> e = aug.exp();
  return {e.template topLeftCorner<N, N>(), e.template topRightCorner<N, M>()};
}

}  // namespace pointing::models
