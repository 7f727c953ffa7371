#pragma once
// Magnetometer hard/soft-iron calibration: corrected = soft_iron_inv · (raw − offset).
//
// The fit (fit_ellipsoid) is a general 9-parameter quadric least-squares fit
//   A x² + B y² + C z² + 2D xy + 2E xz + 2F yz + 2G x + 2H y + 2I z = 1
// whose centre is the hard iron and whose shape matrix's symmetric square root (scaled to the
// reference field) is the inverse soft iron. Samples come from MagCalCollector while the azimuth axis
// spins (the MX-28 encoder says which part of the turn is covered). Scored by the residual and by the
// fitted field strength and inclination against the WMM values the caller passes in. Start-up code,
// not real-time: it allocates and the serialisers may throw.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "drivers/common/samples.hpp"

namespace pointing::estimate {

struct MagCalibration {
  Eigen::Vector3d offset_ut = Eigen::Vector3d::Zero();          // hard iron, chip axes
  Eigen::Matrix3d soft_iron_inv = Eigen::Matrix3d::Identity();  // symmetric
  double field_ut = 0.0;  // the field strength the corrected samples are scaled to (0: unknown)
  // Provenance and score.
  std::int64_t created_unix_s = 0;
  std::uint32_t samples = 0;
  double residual_rms_ut = 0.0;  // RMS of |corrected| − field_ut
  double wmm_field_ut = 0.0;     // WMM F at the site, as passed to the fit
  double fitted_field_ut = 0.0;  // geometric-mean radius of the fitted ellipsoid (in raw µT)
  double inclination_deg = 0.0;  // of the corrected mean field, assuming a level azimuth frame
  double wmm_inclination_deg = 0.0;
  bool valid = false;

  Eigen::Vector3d apply(const Eigen::Vector3d& raw_ut) const { return soft_iron_inv * (raw_ut - offset_ut); }
};

enum class MagFitError : std::uint8_t { too_few_samples, singular, not_an_ellipsoid };

struct MagFitInputs {
  double wmm_field_ut = 0.0;  // WMM total intensity F at the site (0: scale to the fitted radius)
  double wmm_inclination_deg = 0.0;
  std::int64_t created_unix_s = 0;
};

// General ellipsoid fit of raw samples (µT). Needs ≥ 9 samples spread over more than a plane.
std::optional<MagCalibration> fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_ut,
                                            const MagFitInputs& inputs, MagFitError* error = nullptr);

// Collects raw samples during the calibration spin; coverage = azimuth-joint bins with samples.
class MagCalCollector {
 public:
  static constexpr int kBins = 36;  // 10° bins of the azimuth joint angle
  explicit MagCalCollector(std::size_t max_samples = 4000, int min_per_bin = 3);
  // Returns false when the sample was not used (overflow, or the buffer is full).
  bool add(const MagSample& sample, double az_joint_rad);
  // Every bin of one full turn has min_per_bin samples.
  bool has_full_turn() const;
  // The spread of the samples out of their best-fit plane, µT (a single level turn gives ~0: the
  // general 3-D fit then needs tilt diversity as well; fit_ellipsoid reports it as singular).
  double out_of_plane_spread_ut() const;
  int bins_covered() const;
  const std::vector<Eigen::Vector3d>& samples() const { return samples_; }
  void clear();

 private:
  std::size_t max_samples_;
  int min_per_bin_;
  std::vector<Eigen::Vector3d> samples_;
  int bin_counts_[kBins] = {};
};

// Text form (JSON) for the state directory; parse throws std::runtime_error on malformed input.
std::string serialise(const MagCalibration& calibration);
MagCalibration parse_mag_calibration(const std::string& json_text);

}  // namespace pointing::estimate
