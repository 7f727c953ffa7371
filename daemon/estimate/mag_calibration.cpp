#include "daemon/estimate/mag_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "daemon/estimate/frames.hpp"

namespace pointing::estimate {

std::optional<MagCalibration> fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_ut,
                                            const MagFitInputs& inputs, MagFitError* error) {
  auto fail = [error](MagFitError e) {
    if (error != nullptr) {
      *error = e;
    }
    return std::nullopt;
  };
  const auto n = static_cast<Eigen::Index>(raw_ut.size());
  if (n < 9) {
    return fail(MagFitError::too_few_samples);
  }
  // Centre the data first (conditioning), fit the quadric in the shifted coordinates.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : raw_ut) {
    mean += v;
  }
  mean /= static_cast<double>(n);
  double scale = 0.0;
  for (const auto& v : raw_ut) {
    scale = std::max(scale, (v - mean).norm());
  }
  if (!(scale > 0.0)) {
    return fail(MagFitError::singular);
  }
  Eigen::MatrixXd design(n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = (raw_ut[static_cast<std::size_t>(i)] - mean) / scale;
    design.row(i) << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(), 2.0 * p.x() * p.y(), 2.0 * p.x() * p.z(),
        2.0 * p.y() * p.z(), 2.0 * p.x(), 2.0 * p.y(), 2.0 * p.z();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (sv(8) < 1e-6 * sv(0)) {
    return fail(MagFitError::singular);  // e.g. a single level turn: the samples span only a circle
  }
  const Eigen::Matrix<double, 9, 1> c = svd.solve(Eigen::VectorXd::Ones(n));
  Eigen::Matrix3d m;
  m << c(0), c(3), c(4), c(3), c(1), c(5), c(4), c(5), c(2);
  const Eigen::Vector3d v(c(6), c(7), c(8));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig_m(m);
  if (eig_m.eigenvalues().minCoeff() <= 0.0) {
    return fail(MagFitError::not_an_ellipsoid);
  }
  // (p − p0)ᵀ M (p − p0) = 1 + p0ᵀ M p0 with p0 = −M⁻¹ v.
  const Eigen::Vector3d p0 = -m.ldlt().solve(v);
  const double k = 1.0 + p0.dot(m * p0);
  if (!(k > 0.0)) {
    return fail(MagFitError::not_an_ellipsoid);
  }
  // Back to µT: x = mean + scale·p, so (x − x0)ᵀ (M / (k·scale²)) (x − x0) = 1.
  const Eigen::Matrix3d shape = m / (k * scale * scale);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(shape);
  const Eigen::Vector3d radii = eig.eigenvalues().cwiseSqrt().cwiseInverse();
  const double fitted_field = std::cbrt(radii.prod());
  const double target_field = inputs.wmm_field_ut > 0.0 ? inputs.wmm_field_ut : fitted_field;
  // Symmetric square root: |W (x − x0)| = target_field on the ellipsoid.
  const Eigen::Matrix3d sqrt_shape =
      eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();

  MagCalibration cal;
  cal.offset_ut = mean + scale * p0;
  cal.soft_iron_inv = target_field * sqrt_shape;
  cal.field_ut = target_field;
  cal.created_unix_s = inputs.created_unix_s;
  cal.samples = static_cast<std::uint32_t>(n);
  cal.wmm_field_ut = inputs.wmm_field_ut;
  cal.fitted_field_ut = fitted_field;
  cal.wmm_inclination_deg = inputs.wmm_inclination_deg;
  double sq = 0.0;
  Eigen::Vector3d mean_corrected = Eigen::Vector3d::Zero();
  double horizontal_sum = 0.0;
  for (const auto& x : raw_ut) {
    const Eigen::Vector3d y = cal.apply(x);
    sq += (y.norm() - target_field) * (y.norm() - target_field);
    mean_corrected += y;
    horizontal_sum += std::hypot(y.x(), y.y());
  }
  cal.residual_rms_ut = std::sqrt(sq / static_cast<double>(n));
  // Inclination (dip, down positive) of the corrected field for a level azimuth frame (FRD: +z down).
  mean_corrected /= static_cast<double>(n);
  cal.inclination_deg =
      std::atan2(mean_corrected.z(), horizontal_sum / static_cast<double>(n)) * 180.0 / std::numbers::pi;
  cal.valid = true;
  return cal;
}

MagCalCollector::MagCalCollector(std::size_t max_samples, int min_per_bin)
    : max_samples_(max_samples), min_per_bin_(min_per_bin) {
  samples_.reserve(max_samples_);
}

bool MagCalCollector::add(const MagSample& sample, double az_joint_rad) {
  if (sample.overflow || samples_.size() >= max_samples_) {
    return false;
  }
  samples_.push_back(to_eigen(sample.field_ut));
  const int bin =
      std::min(kBins - 1, static_cast<int>(wrap_two_pi(az_joint_rad) / (2.0 * std::numbers::pi) * kBins));
  ++bin_counts_[bin];
  return true;
}

int MagCalCollector::bins_covered() const {
  int covered = 0;
  for (int count : bin_counts_) {
    covered += count >= min_per_bin_ ? 1 : 0;
  }
  return covered;
}

bool MagCalCollector::has_full_turn() const { return bins_covered() == kBins; }

double MagCalCollector::out_of_plane_spread_ut() const {
  if (samples_.size() < 3) {
    return 0.0;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : samples_) {
    mean += v;
  }
  mean /= static_cast<double>(samples_.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : samples_) {
    cov += (v - mean) * (v - mean).transpose();
  }
  cov /= static_cast<double>(samples_.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
}

void MagCalCollector::clear() {
  samples_.clear();
  for (int& count : bin_counts_) {
    count = 0;
  }
}

std::string serialise(const MagCalibration& c) {
  nlohmann::json j;
  j["format"] = "pointingd-mag-calibration-1";
  j["offset_ut"] = {c.offset_ut.x(), c.offset_ut.y(), c.offset_ut.z()};
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    rows.push_back({c.soft_iron_inv(r, 0), c.soft_iron_inv(r, 1), c.soft_iron_inv(r, 2)});
  }
  j["soft_iron_inv"] = rows;
  j["field_ut"] = c.field_ut;
  j["provenance"] = {{"created_unix_s", c.created_unix_s},          {"samples", c.samples},
                     {"residual_rms_ut", c.residual_rms_ut},        {"wmm_field_ut", c.wmm_field_ut},
                     {"fitted_field_ut", c.fitted_field_ut},        {"inclination_deg", c.inclination_deg},
                     {"wmm_inclination_deg", c.wmm_inclination_deg}};
  return j.dump(2);
}

MagCalibration parse_mag_calibration(const std::string& json_text) {
  try {
    const nlohmann::json j = nlohmann::json::parse(json_text);
    if (j.at("format").get<std::string>() != "pointingd-mag-calibration-1") {
      throw std::runtime_error("mag calibration: unknown format");
    }
    MagCalibration c;
    const auto& off = j.at("offset_ut");
    c.offset_ut = Eigen::Vector3d(off.at(0).get<double>(), off.at(1).get<double>(), off.at(2).get<double>());
    const auto& rows = j.at("soft_iron_inv");
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) {
        c.soft_iron_inv(r, col) =
            rows.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(col)).get<double>();
      }
    }
    c.field_ut = j.at("field_ut").get<double>();
    const auto& p = j.at("provenance");
    c.created_unix_s = p.at("created_unix_s").get<std::int64_t>();
    c.samples = p.at("samples").get<std::uint32_t>();
    c.residual_rms_ut = p.at("residual_rms_ut").get<double>();
    c.wmm_field_ut = p.at("wmm_field_ut").get<double>();
    c.fitted_field_ut = p.at("fitted_field_ut").get<double>();
    c.inclination_deg = p.at("inclination_deg").get<double>();
    c.wmm_inclination_deg = p.at("wmm_inclination_deg").get<double>();
    c.valid = true;
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("mag calibration: ") + e.what());
  }
}

}  // namespace pointing::estimate
