#pragma once
// A star camera on a pseudo-terminal: the driver opens device_path() as its serial port, the owner
// (a test or the bench) writes the camera's lines (starcam_lines.hpp). The camera adds nothing to
// the serial line's far end, so it is that end.
#include "tests/fakes/common/fake_serial_pty.hpp"

namespace pointing::fakes::starcam {

using FakeStarcamPty = FakeSerialPty;

}  // namespace pointing::fakes::starcam
