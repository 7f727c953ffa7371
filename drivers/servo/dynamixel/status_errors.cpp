#include "drivers/servo/dynamixel/status_errors.hpp"

namespace pointing::drivers::dynamixel {

const char* v1_error_bit_name(int bit_index) noexcept {
  switch (bit_index) {
    case 0:
      return "input voltage";
    case 1:
      return "angle limit";
    case 2:
      return "overheating";
    case 3:
      return "range";
    case 4:
      return "checksum";
    case 5:
      return "overload";
    case 6:
      return "instruction";
    default:
      return "reserved";
  }
}

const char* v2_error_number_name(std::uint8_t number) noexcept {
  switch (static_cast<V2ErrorNumber>(number)) {
    case V2ErrorNumber::none:
      return "none";
    case V2ErrorNumber::result_fail:
      return "result fail";
    case V2ErrorNumber::instruction:
      return "instruction error";
    case V2ErrorNumber::crc:
      return "CRC error";
    case V2ErrorNumber::data_range:
      return "data range error";
    case V2ErrorNumber::data_length:
      return "data length error";
    case V2ErrorNumber::data_limit:
      return "data limit error";
    case V2ErrorNumber::access:
      return "access error";
  }
  return "unknown error number";
}

std::string describe_status_error(Protocol protocol, std::uint8_t error) {
  if (error == 0) {
    return "none";
  }
  std::string out;
  if (protocol == Protocol::v1) {
    for (int bit = 0; bit < 8; ++bit) {
      if ((error & (1U << bit)) != 0) {
        if (!out.empty()) {
          out += '|';
        }
        out += v1_error_bit_name(bit);
      }
    }
    return out;
  }
  const auto number = static_cast<std::uint8_t>(error & 0x7F);
  if (number != 0) {
    out = v2_error_number_name(number);
  }
  if ((error & kV2AlertBit) != 0) {
    out += out.empty() ? "alert" : ", alert";
  }
  return out;
}

bool status_rejects_instruction(Protocol protocol, std::uint8_t error) noexcept {
  if (protocol == Protocol::v1) {
    constexpr auto kRejecting = static_cast<std::uint8_t>(
        static_cast<unsigned>(V1ErrorBit::angle_limit) | static_cast<unsigned>(V1ErrorBit::range) |
        static_cast<unsigned>(V1ErrorBit::checksum) | static_cast<unsigned>(V1ErrorBit::instruction));
    return (error & kRejecting) != 0;
  }
  return (error & 0x7F) != 0;
}

}  // namespace pointing::drivers::dynamixel
