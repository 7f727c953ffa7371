#include "tests/bench/world/world.hpp"

#include <cmath>
#include <numbers>

#include "daemon/sky/observed.hpp"
#include "daemon/sky/time_scales.hpp"

namespace pointing::bench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;
// Standard gravity (CGPM 1901; the value the MPU datasheet's "g" refers to).
constexpr double kGravityMps2 = 9.80665;
// WGS-84 equatorial radius; north/east drift → lat/lon on a sphere is ample for a few km of drift.
constexpr double kEarthRadiusM = 6378137.0;
// CONTROL.md §4: the flight-train pendulum mode is 0.2 Hz.
constexpr double kSwingF0Hz = 0.2;
// The field changes slowly along the track; the target moves ≤ 0.004 °/s (sidereal): refresh both at
// 1 Hz and propagate the target linearly with its rates in between (second-order error < 1e-6°).
constexpr double kSlowUpdatePeriodS = 1.0;
// GPS velocity accuracy 0.1 m/s (Globalsat EM-406A/EM-408 product manuals, SiRF StarIII: "Velocity
// 0.1 m/s"), taken as 1σ per horizontal axis, a fresh error each 1 Hz solution (Doppler velocity
// errors are nearly white from one solution to the next; ⚠ the manuals give no correlation).
constexpr double kGpsVelocitySigmaMps = 0.1;

Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

Eigen::Vector3d azel_to_ned(double az_deg, double el_deg) {
  const double az = az_deg * kDegToRad;
  const double el = el_deg * kDegToRad;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el)};
}

double wrap360(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0.0 ? w + 360.0 : w;
}

}  // namespace

MagDistortion hmc5883l_distortion() {
  MagDistortion d;
  d.hard_iron_ut = Eigen::Vector3d(4.0, -2.5, 1.5);
  d.soft_iron << 1.03, 0.01, 0.0,  //
      0.01, 0.98, 0.005,           //
      0.0, 0.005, 1.01;
  return d;
}

MagDistortion ak8975_distortion() {
  MagDistortion d;
  d.hard_iron_ut = Eigen::Vector3d(-3.0, 2.0, 5.0);
  d.soft_iron << 0.99, -0.008, 0.0,  //
      -0.008, 1.02, 0.0,             //
      0.0, 0.0, 1.0;
  return d;
}

double World::swing_length_m() {
  const double w0 = 2.0 * kPi * kSwingF0Hz;
  return kGravityMps2 / (w0 * w0);  // 6.21 m
}

World::World(const Scenario& scenario, std::uint64_t seed, const sky::WmmModel& wmm, double dt_s)
    : scenario_(scenario),
      wmm_(wmm),
      dt_s_(dt_s),
      disturbance_(scenario.disturbance, dt_s, disturbance::mix_seed(seed, 10)),
      hit_rng_(disturbance::mix_seed(seed, 11)),
      gps_rng_(disturbance::mix_seed(seed, 12)) {
  mx28_.reset(0.0);
  pwm_.reset(0.0);
  if (scenario_.ground_hits.enabled) {
    next_hit_s_ = std::exponential_distribution<double>(scenario_.ground_hits.rate_per_s)(hit_rng_);
  }
  truth_.utc_ns = scenario_.start_utc_ns;
  update_position();
  update_field();
  update_target();
  update_kinematics();
}

void World::update_position() {
  const FlightTrack& tr = scenario_.track;
  const double t = truth_.t_s;
  double h = tr.start_height_m + tr.ascent_mps * t;
  if (tr.ascent_mps > 0.0 && h > tr.ceiling_m) h = tr.ceiling_m;
  truth_.height_m = h;
  // The drift plus the payload's own motion: the swing's pivot is pushed (CONTROL.md §4's forcing, see
  // update_kinematics()), so the payload's velocity is the integral of what its accelerometer senses,
  // and the receiver (on the payload) measures that, not the drift alone.
  const double north_m = tr.drift_north_mps * t + swing_offset_ne_m_.x();
  const double east_m = tr.drift_east_mps * t + swing_offset_ne_m_.y();
  truth_.lat_deg = tr.launch_lat_deg + north_m / kEarthRadiusM * kRadToDeg;
  truth_.lon_deg =
      tr.launch_lon_deg + east_m / (kEarthRadiusM * std::cos(tr.launch_lat_deg * kDegToRad)) * kRadToDeg;

  const std::int64_t second = truth_.utc_ns / 1'000'000'000LL;
  if (second != gps_noise_second_) {
    gps_noise_second_ = second;
    std::normal_distribution<double> n(0.0, kGpsVelocitySigmaMps);
    gps_velocity_error_ne_mps_ = {n(gps_rng_), n(gps_rng_)};
  }
  const Eigen::Vector2d v_ne = Eigen::Vector2d(tr.drift_north_mps, tr.drift_east_mps) +
                               swing_velocity_ne_mps_ + gps_velocity_error_ne_mps_;
  fakes::gps::FakeGpsState& g = inputs_.gps;
  g.utc_unix_ns = truth_.utc_ns;
  g.lat_deg = truth_.lat_deg;
  g.lon_deg = truth_.lon_deg;
  g.height_hae_m = truth_.height_m;
  g.speed_mps = v_ne.norm();
  g.track_deg = wrap360(std::atan2(v_ne.y(), v_ne.x()) * kRadToDeg);
}

void World::update_field() {
  if (truth_.t_s - last_field_s_ < kSlowUpdatePeriodS) return;
  last_field_s_ = truth_.t_s;
  const sky::MagneticField f =
      wmm_.field(truth_.lat_deg, truth_.lon_deg, truth_.height_m, sky::decimal_year(truth_.utc_ns));
  field_ned_ut_ = Eigen::Vector3d(f.x_nt, f.y_nt, f.z_nt) * 1e-3;
}

void World::update_target() {
  if (truth_.t_s - last_target_s_ >= kSlowUpdatePeriodS) {
    last_target_s_ = truth_.t_s;
    const sky::Site site{truth_.lat_deg, truth_.lon_deg, truth_.height_m};
    const auto place = sky::observe(scenario_.target, truth_.utc_ns, site, sky::Weather{});
    if (place) {
      target_az0_deg_ = place->az_deg;
      target_el0_deg_ = place->el_deg;
      target_az_rate_dps_ = place->az_rate_dps;
      target_el_rate_dps_ = place->el_rate_dps;
      target_t0_s_ = truth_.t_s;
    }
  }
  const double dt = truth_.t_s - target_t0_s_;
  truth_.target_az_deg = wrap360(target_az0_deg_ + target_az_rate_dps_ * dt);
  truth_.target_el_deg = target_el0_deg_ + target_el_rate_dps_ * dt;
}

void World::pose_base(const Eigen::Matrix3d& pose, double move_s) {
  pose_from_ = base_pose();
  const Eigen::AngleAxisd step(pose_from_.transpose() * pose);
  pose_axis_ = step.axis();
  pose_angle_rad_ = step.angle();
  pose_start_s_ = truth_.t_s;
  pose_end_s_ = truth_.t_s + std::max(move_s, dt_s_);
}

Eigen::Matrix3d World::base_pose() const {
  const double t = std::clamp((truth_.t_s - pose_start_s_) / (pose_end_s_ - pose_start_s_), 0.0, 1.0);
  const double u = pose_end_s_ > pose_start_s_ ? 0.5 * (1.0 - std::cos(kPi * t)) : 1.0;
  return pose_from_ * Eigen::AngleAxisd(u * pose_angle_rad_, pose_axis_).toRotationMatrix();
}

void World::release_base(double ramp_s) {
  if (!base_held()) return;
  motion_gain_start_s_ = truth_.t_s;
  motion_gain_ramp_s_ = std::max(ramp_s, 0.0);
  azimuth_at_release_deg_ = disturbance_.current().azimuth.angle_deg;
}

World::MotionGain World::motion_gain() const {
  if (base_held()) return {0.0, 0.0, 0.0};
  const double t = truth_.t_s - motion_gain_start_s_;
  if (motion_gain_ramp_s_ <= 0.0 || t >= motion_gain_ramp_s_) return {};
  const double w = kPi / motion_gain_ramp_s_;
  return {0.5 * (1.0 - std::cos(w * t)), 0.5 * w * std::sin(w * t), 0.5 * w * w * std::cos(w * t)};
}

namespace {
// One axis of base motion under the gain s(t): (s·a)' = s·ȧ + ṡ·a, (s·a)'' = s·ä + 2ṡ·ȧ + s̈·a.
disturbance::AxisSample scaled_axis(const disturbance::AxisSample& a, double s, double sd, double sdd) {
  disturbance::AxisSample o = a;
  o.angle_deg = s * a.angle_deg;
  o.rate_dps = s * a.rate_dps + sd * a.angle_deg;
  o.accel_dps2 = s * a.accel_dps2 + 2.0 * sd * a.rate_dps + sdd * a.angle_deg;
  o.swing_angle_deg = s * a.swing_angle_deg;
  o.swing_rate_dps = s * a.swing_rate_dps + sd * a.swing_angle_deg;
  o.swing_accel_dps2 = s * a.swing_accel_dps2 + 2.0 * sd * a.swing_rate_dps + sdd * a.swing_angle_deg;
  return o;
}
}  // namespace

void World::update_kinematics() {
  const MotionGain g = motion_gain();
  disturbance::Sample d = disturbance_.current();
  d.azimuth.angle_deg -= azimuth_at_release_deg_;  // header: the spin fades in from where it is
  d.azimuth = scaled_axis(d.azimuth, g.s, g.s_dot, g.s_ddot);
  d.elevation = scaled_axis(d.elevation, g.s, g.s_dot, g.s_ddot);
  d.tilt = scaled_axis(d.tilt, g.s, g.s_dot, g.s_ddot);
  // Ground hits: full-sine rate pulses (tip and return) on elevation and tilt.
  double hit_el_angle = 0.0, hit_el_rate = 0.0, hit_tilt_angle = 0.0, hit_tilt_rate = 0.0;
  const GroundHits& gh = scenario_.ground_hits;
  for (const Pulse& p : hits_) {
    const double u = (truth_.t_s - p.start_s) / gh.duration_s;
    if (u < 0.0 || u >= 1.0) continue;
    const double rate = gh.peak_rate_dps * std::sin(2.0 * kPi * u);
    const double angle = gh.peak_rate_dps * gh.duration_s / (2.0 * kPi) * (1.0 - std::cos(2.0 * kPi * u));
    hit_el_rate += p.el_sign * rate;
    hit_el_angle += p.el_sign * angle;
    hit_tilt_rate += p.tilt_sign * rate;
    hit_tilt_angle += p.tilt_sign * angle;
  }

  // Base attitude: Z-Y-X Euler (heading, pitch, roll) = (initial heading + azimuth spin, elevation
  // swing, tilt swing); R_base_to_ned = Rz(ψ)·Ry(θ)·Rx(φ).
  const double psi = (scenario_.initial_heading_deg + d.azimuth.angle_deg) * kDegToRad;
  const double theta = (d.elevation.angle_deg + hit_el_angle) * kDegToRad;
  const double phi = (d.tilt.angle_deg + hit_tilt_angle) * kDegToRad;
  const double psi_dot = d.azimuth.rate_dps * kDegToRad;
  const double theta_dot = (d.elevation.rate_dps + hit_el_rate) * kDegToRad;
  const double phi_dot = (d.tilt.rate_dps + hit_tilt_rate) * kDegToRad;
  Eigen::Matrix3d r_base = rot_z(psi) * rot_y(theta) * rot_x(phi);
  // Body rates from Z-Y-X Euler rates (e.g. Titterton & Weston, Strapdown Inertial Navigation, §3.6).
  Eigen::Vector3d w_base(phi_dot - psi_dot * std::sin(theta),
                         theta_dot * std::cos(phi) + psi_dot * std::sin(phi) * std::cos(theta),
                         -theta_dot * std::sin(phi) + psi_dot * std::cos(phi) * std::cos(theta));
  if (base_held()) {
    // Ground pose P(t) on top: R = P·B, body rate = Bᵀ·ω_P + ω_B, with ω_P = u̇·θ·axis (P's own axes).
    const double span_s = pose_end_s_ - pose_start_s_;
    const double t = span_s > 0.0 ? (truth_.t_s - pose_start_s_) / span_s : 1.0;
    const double u_dot = t > 0.0 && t < 1.0 ? 0.5 * kPi / span_s * std::sin(kPi * t) : 0.0;
    w_base += r_base.transpose() * (u_dot * pose_angle_rad_ * pose_axis_);
    r_base = base_pose() * r_base;
  }

  const double az = mx28_.joint_rad();
  const double el = pwm_.joint_deg() * kDegToRad;
  const double az_rate = az_mean_rate_rps_;
  const double el_rate = el_mean_rate_dps_ * kDegToRad;
  const Eigen::Matrix3d r_az = r_base * rot_z(az);
  const Eigen::Matrix3d r_el = r_az * rot_y(el);  // daemon/common/README.md
  const Eigen::Vector3d w_az = rot_z(az).transpose() * w_base + Eigen::Vector3d(0.0, 0.0, az_rate);
  const Eigen::Vector3d w_el = rot_y(el).transpose() * w_az + Eigen::Vector3d(0.0, el_rate, 0.0);

  // Specific force: the flight train swings as a pendulum of length L about a pivot above the
  // payload; the payload hangs along the string u = Rz(ψ)·Ry(θs)·Rx(φs)·e_z (the 0.2 Hz swing parts of
  // elevation and tilt). Bob acceleration a = L·ü; f = a − g (CONTROL.md §5: the accelerometer follows
  // the string). Rocking and spin are rotations about the IMU (lever arm neglected: ⚠ the IMU is taken
  // at the gimbal centre); the spin's Coriolis coupling into the swing plane is neglected.
  const double ts = d.elevation.swing_angle_deg * kDegToRad, tsd = d.elevation.swing_rate_dps * kDegToRad,
               tsdd = d.elevation.swing_accel_dps2 * kDegToRad;
  const double fs = d.tilt.swing_angle_deg * kDegToRad, fsd = d.tilt.swing_rate_dps * kDegToRad,
               fsdd = d.tilt.swing_accel_dps2 * kDegToRad;
  const double st = std::sin(ts), ct = std::cos(ts), sf = std::sin(fs), cf = std::cos(fs);
  const Eigen::Vector3d u_dd(-st * cf * tsd * tsd - 2.0 * ct * sf * tsd * fsd - st * cf * fsd * fsd +
                                 ct * cf * tsdd - st * sf * fsdd,
                             sf * fsd * fsd - cf * fsdd,
                             -ct * cf * tsd * tsd + 2.0 * st * sf * tsd * fsd - ct * cf * fsd * fsd -
                                 st * cf * tsdd - ct * sf * fsdd);
  const Eigen::Vector3d a_ned = rot_z(psi) * (swing_length_m() * u_dd);
  payload_accel_ned_mps2_ = a_ned;
  const Eigen::Vector3d f_ned = a_ned - Eigen::Vector3d(0.0, 0.0, kGravityMps2);

  inputs_.specific_force_elev_mps2 = r_el.transpose() * f_ned;
  inputs_.rate_elev_rps = w_el;
  const MagDistortion hd = hmc5883l_distortion();
  const MagDistortion ad = ak8975_distortion();
  inputs_.field_hmc_ut = hd.soft_iron * (r_az.transpose() * field_ned_ut_) + hd.hard_iron_ut;
  inputs_.field_ak_ut = ad.soft_iron * (r_el.transpose() * field_ned_ut_) + ad.hard_iron_ut;

  // The MX-28's load sees the base's angular acceleration about the azimuth axis as a reaction torque.
  mx28_.set_load_torque(-mx28_.params().load_inertia_kgm2 * d.azimuth.accel_dps2 * kDegToRad);

  truth_.base_heading_deg = wrap360(psi * kRadToDeg);
  truth_.base_pitch_deg = theta * kRadToDeg;
  truth_.base_roll_deg = phi * kRadToDeg;
  truth_.az_joint_deg = az * kRadToDeg;
  truth_.el_joint_deg = pwm_.joint_deg();
  truth_.r_elev_to_ned = r_el;
  truth_.boresight_ned = r_el.col(0);
  truth_.boresight_az_deg = wrap360(std::atan2(r_el(1, 0), r_el(0, 0)) * kRadToDeg);
  truth_.boresight_el_deg = std::asin(std::clamp(-r_el(2, 0), -1.0, 1.0)) * kRadToDeg;
  truth_.target_ned = azel_to_ned(truth_.target_az_deg, truth_.target_el_deg);
  truth_.error_deg = std::atan2(truth_.boresight_ned.cross(truth_.target_ned).norm(),
                                truth_.boresight_ned.dot(truth_.target_ned)) *
                     kRadToDeg;
}

void World::step() {
  disturbance_.step();
  const double az_before_rad = mx28_.joint_rad();
  const double el_before_deg = pwm_.joint_deg();
  mx28_.advance(dt_s_);
  pwm_.advance(dt_s_);
  // A rate gyro integrates the angle actually turned: feed it the joints' mean rate over the step,
  // not the servo models' rate at their last 0.1 ms substep (the hobby servo creeps in single
  // substeps at the edge of its dead band, so its end-of-step rate is almost always 0, and the
  // MX-28's backlash engagement moves the joint without a rate).
  az_mean_rate_rps_ = (mx28_.joint_rad() - az_before_rad) / dt_s_;
  el_mean_rate_dps_ = (pwm_.joint_deg() - el_before_deg) / dt_s_;
  // The payload's velocity over the drift track (semi-implicit Euler on the last step's acceleration).
  swing_velocity_ne_mps_ += dt_s_ * payload_accel_ned_mps2_.head<2>();
  swing_offset_ne_m_ += dt_s_ * swing_velocity_ne_mps_;
  truth_.t_s += dt_s_;
  truth_.utc_ns = scenario_.start_utc_ns + static_cast<std::int64_t>(std::llround(truth_.t_s * 1e9));
  while (scenario_.ground_hits.enabled && next_hit_s_ <= truth_.t_s) {
    std::bernoulli_distribution coin(0.5);
    if (!base_held()) {  // no ground hits on the launch pad
      hits_.push_back(Pulse{next_hit_s_, coin(hit_rng_) ? 1.0 : -1.0, coin(hit_rng_) ? 1.0 : -1.0});
      ++ground_hits_started_;
    }
    next_hit_s_ += std::exponential_distribution<double>(scenario_.ground_hits.rate_per_s)(hit_rng_);
  }
  std::erase_if(hits_,
                [&](const Pulse& p) { return truth_.t_s - p.start_s >= scenario_.ground_hits.duration_s; });
  update_position();
  update_field();
  update_target();
  update_kinematics();
}

}  // namespace pointing::bench
