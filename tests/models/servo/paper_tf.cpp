#include "tests/models/servo/paper_tf.hpp"

#include "tests/models/servo/zoh.hpp"

namespace pointing::models {

PaperTfPlant::PaperTfPlant(double dt_s, const PaperTfParams& p) : dt_s_(dt_s) {
  // Controllable canonical form of num / (a3 s³ + a2 s² + a1 s), states [θ, θ', θ''].
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a(0, 1) = 1.0;
  a(1, 2) = 1.0;
  a(2, 1) = -p.a1 / p.a3;
  a(2, 2) = -p.a2 / p.a3;
  Eigen::Matrix<double, 3, 1> b = Eigen::Matrix<double, 3, 1>::Zero();
  b(2) = p.numerator / p.a3;
  const auto d = discretise_zoh<3, 1>(a, b, dt_s);
  ad_ = d.ad;
  bd_ = d.bd;
}

void PaperTfPlant::reset(double angle_rad) {
  x_.setZero();
  x_(0) = angle_rad;
}

double PaperTfPlant::step(double u) {
  x_ = ad_ * x_ + bd_ * u;
  return x_(0);
}

}  // namespace pointing::models
