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
//
// A single turn on a level base traces a circle: the quadric is then undetermined along the spin axis.
// When the samples' spread out of their best-fit plane is below MagFitInputs::min_out_of_plane_spread_ut
// (or the 3-D fit is singular) fit_ellipsoid falls back to a planar fit: a 5-parameter conic
//   A a² + B b² + 2C ab + 2D a + 2E b = 1
// of the samples projected on the plane ⟂ the spin axis gives the in-plane hard iron and the 2×2 inverse
// soft iron scaled to the WMM horizontal field H = F·cos I. The tilt of the samples' best-fit plane
// (normal ≈ the spin axis) gives, for a symmetric soft iron, its coupling column; along the spin axis the
// soft iron is 1 and the offset is the mean along the axis minus F·sin I (left 0 without WMM F).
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
  // Planar fit (one level turn, see above). Then residual_rms_ut is the in-plane RMS of
  // |corrected_in_plane| − horizontal_field_ut, fitted_field_ut = fitted_horizontal_ut / cos(WMM I)
  // (comparable to WMM F; the raw in-plane radius when F is not given) and inclination_deg is by
  // construction the WMM's (not an independent check).
  bool planar = false;
  // Planar: the spin axis (chip axes, down): the caller's spin_axis_down_chip, or the samples' plane
  // normal when the two differ by more than 10° (then the given axis cannot be this chip's).
  Eigen::Vector3d spin_axis_chip = Eigen::Vector3d::Zero();
  double horizontal_field_ut = 0.0;       // in-plane radius the corrected samples are scaled to
  double fitted_horizontal_ut = 0.0;      // geometric-mean radius of the fitted ellipse (raw µT)
  bool out_of_plane_offset_known = true;  // false: no WMM F given, offset along the normal left 0
  double out_of_plane_spread_ut = 0.0;    // RMS of the samples about their best-fit plane

  Eigen::Vector3d apply(const Eigen::Vector3d& raw_ut) const { return soft_iron_inv * (raw_ut - offset_ut); }
};

enum class MagFitError : std::uint8_t { too_few_samples, singular, not_an_ellipsoid };

// Below this out-of-plane spread the 3-D fit is not trusted and the planar fit is used. One HMC5883L
// sample has σ = 0.2 µT per axis ("2 milli-gauss field resolution", datasheet features; the sensor
// model's noise_ut): a perfectly planar turn already shows ≈ 0.2 µT of spread. 10σ = 2 µT keeps the
// noise below 1 % of the out-of-plane variance the 3-D fit has to explain; 2 µT is ≈ 4° of tilt
// excursion of a 30 µT horizontal field. tests/estimate/mag_planar_fit_test.cpp measures both sides.
inline constexpr double kHmc5883lNoiseUt = 0.2;
inline constexpr double kMinOutOfPlaneSpreadUt = 10.0 * kHmc5883lNoiseUt;

struct MagFitInputs {
  // WMM total intensity F at the site (0: not given; scale to the fitted radius). F > 0 means the
  // caller also gave the WMM inclination (0° is then the magnetic equator, not "unknown").
  double wmm_field_ut = 0.0;
  double wmm_inclination_deg = 0.0;
  std::int64_t created_unix_s = 0;
  // Planar fit only: the azimuth (spin) axis pointing down, in chip axes, used to sign the plane
  // normal so that the out-of-plane offset removes F·sin I (dip, down positive). Default: the chip's
  // z is the azimuth frame's FRD z.
  Eigen::Vector3d spin_axis_down_chip = Eigen::Vector3d::UnitZ();
  double min_out_of_plane_spread_ut = kMinOutOfPlaneSpreadUt;
};

// Ellipsoid fit of raw samples (µT). Needs ≥ 9 finite samples; with out-of-plane spread below
// inputs.min_out_of_plane_spread_ut (or a singular 3-D fit) it falls back to the planar fit, which needs
// the samples to span an ellipse (a line or a point is `singular`). Never returns non-finite values.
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
  // RMS of the samples about their best-fit plane, µT (a single level turn gives ≈ the 0.2 µT noise:
  // below kMinOutOfPlaneSpreadUt fit_ellipsoid uses the planar fit).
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
