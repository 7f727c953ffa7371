#pragma once
// Every parameter of the bench world that differs from one payload, site or flight to the next, in
// one struct; drawn per seed from a real unit's spread (draw_world_params) and overridable key by key
// by a world file (`pointing-bench --world FILE.toml`). The sources and ranges are in
// docs/WORLD_MODEL.md; tests/bench/worlds/typical.toml lists every key. A world file never reaches
// the daemon.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "daemon/common/result.hpp"

namespace pointing::bench {

struct MagneticParams {
  double declination_anomaly_deg = 0.0;  // true declination minus WMM's
  double inclination_anomaly_deg = 0.0;
  double intensity_anomaly_nt = 0.0;
  Eigen::Vector3d hard_iron_ut = Eigen::Vector3d::Zero();  // HMC5883L sensor frame
  double servo_current_field_ut_per_a = 0.0;               // at the HMC5883L, per A of MX-28 current
  // Small rotation (about the IMU's x, y, z at elevation 0) from the IMU frame to the HMC5883L's.
  Eigen::Vector3d misalignment_deg = Eigen::Vector3d::Zero();
};

struct ImuParams {
  double ground_temperature_c = 25.0;  // die temperature during the ground calibrations
  double window_temperature_c = 25.0;  // die temperature in a flight's measured window
  // Die temperature in the cold box the team repeats the six-position calibration in: a setting of the
  // team's ground equipment, not drawn per seed.
  double cold_box_temperature_c = -20.0;
  Eigen::Vector3d accel_offset_tempco_mg_per_c = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_tempco_dps_per_c = Eigen::Vector3d::Zero();
  double cross_axis_pct = 0.0;  // magnitude of every off-diagonal term (signs drawn per seed)
  // Small rotation (about the IMU's x, y, z) from the IMU's frame to the boresight's.
  Eigen::Vector3d boresight_misalignment_deg = Eigen::Vector3d::Zero();
};

struct TrainParams {
  double length_m = 6.21;  // the pendulum's true length, pivot to the payload
};

struct GpsParams {
  double latency_s = 0.0;             // epoch to the burst's first byte
  double velocity_smoothing_s = 0.0;  // the receiver's velocity filter time constant (0: none)
};

struct GimbalParams {
  double azimuth_gear_backlash_deg = 0.0;  // the 2:1 external gear's, at the gimbal
  double azimuth_bearing_friction_nm = 7.4e-5;
  double elevation_dead_band_deg = 0.2;
  double elevation_load_droop_deg = 0.0;  // the camera's unbalance deflecting the servo, at elevation 0
};

struct FlightParams {
  // Where the float or ascent window starts relative to the launch site (the ascent's drift).
  double ascent_drift_north_km = 0.0;
  double ascent_drift_east_km = 0.0;
};

// The payload's star camera (docs/WORLD_MODEL.md "Star camera"): StarSense-like, 10° field, riding
// the elevation stage beside the instrument.
struct StarCameraParams {
  bool enabled = true;
  double rate_hz = 1.0;                   // exposures per second
  double noise_arcsec = 30.0;             // 1σ per axis across the boresight
  double roll_noise_factor = 6.0;         // the roll's 1σ in units of noise_arcsec (a 10° field)
  double latency_s = 0.5;                 // exposure to the solution's line on the wire
  double max_rate_dps = 0.5;              // stars moving faster during the exposure smear: no solution
  double field_deg = 10.0;                // the field of view (StarSense: 10°)
  double false_solution_fraction = 0.01;  // confident, wrong solutions (lost-in-space mismatches)
  double sun_limit_deg = -12.0;           // the Sun above this at the payload: daylight, no solution
  // The camera's true frame against the boresight, beyond what the payload team surveyed (°).
  Eigen::Vector3d alignment_error_deg = Eigen::Vector3d::Zero();
};

struct WorldParams {
  MagneticParams magnetic;
  ImuParams imu;
  TrainParams train;
  GpsParams gps;
  GimbalParams gimbal;
  FlightParams flight;
  StarCameraParams star_camera;
  // A perfect world: no anomaly, iron, misalignment, temperature change, latency or backlash; the
  // train 6.21 m. For kinematics tests only.
  static WorldParams ideal();
};

// A world file's keys: each one given replaces the seed's draw of that parameter alone.
struct WorldOverrides {
  std::optional<double> declination_anomaly_deg, inclination_anomaly_deg, intensity_anomaly_nt;
  std::optional<Eigen::Vector3d> hard_iron_ut;
  std::optional<double> servo_current_field_ut_per_a;
  std::optional<Eigen::Vector3d> magnetic_misalignment_deg;
  std::optional<double> ground_temperature_c, window_temperature_c, cold_box_temperature_c;
  std::optional<Eigen::Vector3d> accel_offset_tempco_mg_per_c, gyro_bias_tempco_dps_per_c;
  std::optional<double> cross_axis_pct;
  std::optional<Eigen::Vector3d> boresight_misalignment_deg;
  std::optional<double> train_length_m;
  std::optional<double> gps_latency_s, gps_velocity_smoothing_s;
  std::optional<double> azimuth_gear_backlash_deg, azimuth_bearing_friction_nm, elevation_dead_band_deg,
      elevation_load_droop_deg;
  std::optional<double> ascent_drift_north_km, ascent_drift_east_km;
  std::optional<double> star_camera_enabled, star_camera_rate_hz, star_camera_noise_arcsec,
      star_camera_latency_s, star_camera_max_rate_dps, star_camera_false_solution_fraction;
};

// Parses a world file (TOML). Errors name the file, the key and the line.
Result<WorldOverrides, std::string> load_world_file(const std::string& path);
Result<WorldOverrides, std::string> parse_world_toml(const std::string& text, const std::string& source_name);

// The seed's unit, site and flight, with the overrides applied. Each parameter has its own place in
// one random stream, so overriding one key leaves every other parameter's draw as it was.
WorldParams draw_world_params(std::uint64_t seed, const WorldOverrides& overrides = {});

// Cross-axis sensitivity matrices of the seed's unit: I + C, every off-diagonal ±cross_axis_pct %.
Eigen::Matrix3d cross_axis_matrix(double cross_axis_pct, std::uint64_t seed, int sensor_index);

// A small rotation from components (°) about x, y, z.
Eigen::Matrix3d small_rotation(const Eigen::Vector3d& angles_deg);

}  // namespace pointing::bench
