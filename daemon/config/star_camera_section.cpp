// [star_camera] → the link (DevicesConfig) and the estimator's star camera reference (MekfConfig).
#include <Eigen/Geometry>

#include "daemon/common/angles.hpp"
#include "daemon/config/sections.hpp"

namespace pointing::config {

void read_star_camera_section(Section& root, DaemonConfig& c) {
  Section s = root.table("star_camera");
  auto& link = c.devices.star_camera;
  c.devices.star_camera_enabled = s.boolean("enabled", c.devices.star_camera_enabled);
  link.transport = s.choice("transport", "serial", {"serial", "unix"}) == "unix"
                       ? drivers::starcam::StarcamTransport::unix_socket
                       : drivers::starcam::StarcamTransport::serial;
  link.device = s.string("device", link.device);
  link.baud = static_cast<unsigned>(s.integer("baud", link.baud, 1200, 921600));
  link.silence_timeout_s = s.number("silence_timeout_s", link.silence_timeout_s, 0.5, 600.0);
  auto& sc = c.estimate.ours.star_camera;
  // The camera's frame in the elevation frame as roll, pitch, yaw (z-y-x, degrees): what the
  // payload team surveys on the ground, with its 1σ.
  const auto rpy = s.numbers("alignment_rpy_deg", {0.0, 0.0, 0.0}, 3);
  if (rpy.size() == 3) {
    sc.q_camera_to_elev = (Eigen::AngleAxisd(rpy[2] * kDegToRad, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(rpy[1] * kDegToRad, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(rpy[0] * kDegToRad, Eigen::Vector3d::UnitX()))
                              .normalized();
  }
  // The reference's default, 60″ (star_camera_reference.hpp), in the unit a survey gives.
  sc.alignment_sigma_rad = s.number("alignment_sigma_arcsec", 60.0, 0.0, 36000.0) * kArcsecToDeg * kDegToRad;
  sc.gate_sigma = s.number("gate_sigma", sc.gate_sigma, 2.0, 20.0);
  sc.reopen_after = static_cast<int>(s.integer("reopen_after", sc.reopen_after, 2, 100));
  sc.holdoff_s = s.number("holdoff_s", sc.holdoff_s, 0.0, 3600.0);
  s.finish();
}

}  // namespace pointing::config
