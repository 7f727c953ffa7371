#include "drivers/gpio/gpiod_line.hpp"

#include <exception>
#include <gpiod.hpp>
#include <utility>

namespace pointing::drivers::gpio {

const char* to_string(GpioError e) noexcept {
  switch (e) {
    case GpioError::not_requested:
      return "line not requested";
    case GpioError::io_error:
      return "line I/O error";
  }
  return "unknown GPIO error";
}

namespace {

std::string describe(const LineConfig& c) {
  return "GPIO chip '" + c.chip + "' line " + std::to_string(c.offset);
}

// Opens the chip and requests one line; any libgpiod exception becomes a message.
Result<gpiod::line, std::string> request_line(const LineConfig& c, int direction, int default_value) {
  try {
    gpiod::chip chip(c.chip, gpiod::chip::OPEN_LOOKUP);
    if (!chip) {
      return Unexpected{describe(c) + ": no such GPIO chip"};
    }
    if (c.offset >= chip.num_lines()) {
      return Unexpected{describe(c) + ": offset out of range (chip has " + std::to_string(chip.num_lines()) +
                        " lines)"};
    }
    gpiod::line line = chip.get_line(c.offset);
    gpiod::line_request req;
    req.consumer = c.consumer;
    req.request_type = direction;
    req.flags = c.active_low ? gpiod::line_request::FLAG_ACTIVE_LOW : std::bitset<32>{};
    line.request(req, default_value);
    return line;
  } catch (const std::exception& e) {
    return Unexpected{describe(c) + ": " + e.what()};
  }
}

class GpiodOutputLine final : public OutputLine {
 public:
  GpiodOutputLine(gpiod::line line, bool initial) : line_(std::move(line)), last_(initial) {}
  ~GpiodOutputLine() override {
    try {
      line_.release();
    } catch (...) {  // destructor: nothing useful to do with a release failure
    }
  }
  Result<void, GpioError> set_active(bool active) noexcept override {
    try {
      line_.set_value(active ? 1 : 0);  // libgpiod applies FLAG_ACTIVE_LOW itself
    } catch (...) {
      return Unexpected{GpioError::io_error};
    }
    last_ = active;
    return {};
  }
  bool last_set_active() const noexcept override { return last_; }

 private:
  gpiod::line line_;
  bool last_;
};

class GpiodInputLine final : public InputLine {
 public:
  explicit GpiodInputLine(gpiod::line line) : line_(std::move(line)) {}
  ~GpiodInputLine() override {
    try {
      line_.release();
    } catch (...) {
    }
  }
  Result<bool, GpioError> read_active() noexcept override {
    try {
      return line_.get_value() != 0;
    } catch (...) {
      return Unexpected{GpioError::io_error};
    }
  }

 private:
  gpiod::line line_;
};

}  // namespace

Result<std::unique_ptr<OutputLine>, std::string> open_gpiod_output(const LineConfig& config) {
  auto line = request_line(config, gpiod::line_request::DIRECTION_OUTPUT, config.initial_active ? 1 : 0);
  if (!line) {
    return Unexpected{line.error()};
  }
  return std::unique_ptr<OutputLine>(
      std::make_unique<GpiodOutputLine>(std::move(*line), config.initial_active));
}

Result<std::unique_ptr<InputLine>, std::string> open_gpiod_input(const LineConfig& config) {
  auto line = request_line(config, gpiod::line_request::DIRECTION_INPUT, 0);
  if (!line) {
    return Unexpected{line.error()};
  }
  return std::unique_ptr<InputLine>(std::make_unique<GpiodInputLine>(std::move(*line)));
}

}  // namespace pointing::drivers::gpio
