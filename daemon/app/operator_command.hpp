#pragma once
// Commands from the status socket to the RT loop (I/O thread → SPSC → RT thread). Plain data so
// it crosses the queue by copy; the I/O thread validates everything before pushing.
#include <cstdint>

namespace pointing::app {

enum class OperatorCommandKind : std::uint8_t { stow, hold, resume, calibrate_magnetometer, target_azel };

struct OperatorCommand {
  OperatorCommandKind kind = OperatorCommandKind::hold;
  std::int64_t t_mono_ns = 0;
  double az_deg = 0;  // target_azel
  double el_deg = 0;
};

}  // namespace pointing::app
