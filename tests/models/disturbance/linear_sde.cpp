#include "tests/models/disturbance/linear_sde.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace pointing::disturbance {

template <int N>
DiscreteSde<N> discretise(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, 1>& b,
                          double dt_s) {
  Eigen::Matrix<double, 2 * N, 2 * N> m = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  m.template topLeftCorner<N, N>() = -a * dt_s;
  m.template topRightCorner<N, N>() = b * b.transpose() * dt_s;
  m.template bottomRightCorner<N, N>() = a.transpose() * dt_s;
  const Eigen::Matrix<double, 2 * N, 2 * N> e = m.exp();
  DiscreteSde<N> out;
  out.transition = e.template bottomRightCorner<N, N>().transpose();
  Eigen::Matrix<double, N, N> qd = out.transition * e.template topRightCorner<N, N>();
  qd = 0.5 * (qd + qd.transpose());
  out.noise_factor = psd_sqrt<N>(qd);
  return out;
}

template <int N>
Eigen::Matrix<double, N, N> stationary_covariance(const Eigen::Matrix<double, N, N>& a,
                                                  const Eigen::Matrix<double, N, 1>& b) {
  // vec(A P + P Aᵀ) = (I ⊗ A + A ⊗ I) vec(P).
  constexpr int kN2 = N * N;
  Eigen::Matrix<double, kN2, kN2> k = Eigen::Matrix<double, kN2, kN2>::Zero();
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      for (int r = 0; r < N; ++r) {
        // Column-major vec: element (row, col) at col*N + row.
        k(j * N + i, j * N + r) += a(i, r);  // (A P)(i,j) = Σ_r A(i,r) P(r,j)
        k(j * N + i, r * N + i) += a(j, r);  // (P Aᵀ)(i,j) = Σ_r P(i,r) A(j,r)
      }
    }
  }
  const Eigen::Matrix<double, N, N> q = b * b.transpose();
  const Eigen::Matrix<double, kN2, 1> rhs = -Eigen::Map<const Eigen::Matrix<double, kN2, 1>>(q.data());
  const Eigen::Matrix<double, kN2, 1> p = k.fullPivLu().solve(rhs);
  Eigen::Matrix<double, N, N> out = Eigen::Map<const Eigen::Matrix<double, N, N>>(p.data());
  return 0.5 * (out + out.transpose());
}

template <int N>
Eigen::Matrix<double, N, N> psd_sqrt(const Eigen::Matrix<double, N, N>& p) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(p);
  const Eigen::Matrix<double, N, 1> d = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}

template DiscreteSde<2> discretise<2>(const Eigen::Matrix<double, 2, 2>&, const Eigen::Matrix<double, 2, 1>&,
                                      double);
template DiscreteSde<3> discretise<3>(const Eigen::Matrix<double, 3, 3>&, const Eigen::Matrix<double, 3, 1>&,
                                      double);
template Eigen::Matrix<double, 2, 2> stationary_covariance<2>(const Eigen::Matrix<double, 2, 2>&,
                                                              const Eigen::Matrix<double, 2, 1>&);
template Eigen::Matrix<double, 2, 2> psd_sqrt<2>(const Eigen::Matrix<double, 2, 2>&);
template Eigen::Matrix<double, 3, 3> psd_sqrt<3>(const Eigen::Matrix<double, 3, 3>&);

}  // namespace pointing::disturbance
