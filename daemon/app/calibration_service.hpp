#pragma once
// Magnetometer calibration on the I/O thread: while the RT loop spins the
// azimuth axis (mode "calibrating"), it forwards each magnetometer sample with the MX-28's joint
// angle; this service collects them (MagCalCollector), fits the ellipsoid once a full turn is
// covered, scores it against the WMM field, stores it with its provenance in the state directory
// and hands it to the RT loop. The fit allocates, which is why it runs here and not in the loop.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "daemon/app/accel_cal_pod.hpp"
#include "daemon/app/mag_cal_pod.hpp"
#include "daemon/app/sky_snapshot.hpp"
#include "daemon/app/state_store.hpp"
#include "daemon/common/seqlock.hpp"
#include "daemon/common/spsc_queue.hpp"
#include "daemon/estimate/mag_calibration.hpp"

namespace pointing::app {

struct CalibrationQueues {
  SpscQueue<MagCalPoint, 512> points;              // RT → I/O
  SpscQueue<MagCalibrationPod, 4> results;         // I/O → RT
  SpscQueue<AccelCorrectionPod, 4> accel_results;  // I/O → RT (AccelCalibrationService)
};

class CalibrationService {
 public:
  CalibrationService(boost::asio::io_context& io, StateStore& state, CalibrationQueues& queues,
                     const Seqlock<SkySnapshot>& sky, double timeout_s = 180.0);
  // Loads state_dir/mag_calibration.json if present (nullopt: none or unreadable, reason logged).
  std::optional<estimate::MagCalibration> load_stored();
  void begin();  // a calibration was requested: clear the collector, start the deadline
  void start();  // timer
  void stop();
  nlohmann::json status() const;

 private:
  void arm();
  void service();
  void finish(std::optional<estimate::MagCalibration> result, const std::string& why);
  std::string path() const;

  boost::asio::io_context& io_;
  StateStore& state_;
  CalibrationQueues& q_;
  const Seqlock<SkySnapshot>& sky_;
  double timeout_s_;
  boost::asio::steady_timer timer_;
  estimate::MagCalCollector collector_;
  bool active_ = false;
  std::int64_t started_mono_ns_ = 0;
  std::optional<estimate::MagCalibration> current_;
  std::string last_result_;
  std::uint64_t attempts_ = 0;
};

}  // namespace pointing::app
