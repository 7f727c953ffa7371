#pragma once
// Status-packet error reporting by name (HARDWARE.md §5.2, §5.3; e-Manual protocol pages).
#include <cstdint>
#include <string>

#include "drivers/servo/dynamixel/packet.hpp"

namespace pointing::drivers::dynamixel {

// Protocol 1.0 ERROR byte bits. The angle-limit bit is 0x02 (bit table, shutdown table and
// DynamixelSDK agree; one e-Manual include says 0x01 — HARDWARE.md §5.2 note).
enum class V1ErrorBit : std::uint8_t {
  input_voltage = 0x01,
  angle_limit = 0x02,
  overheating = 0x04,
  range = 0x08,
  checksum = 0x10,
  overload = 0x20,
  instruction = 0x40,
};
inline constexpr int kV1ErrorBitCount = 7;
const char* v1_error_bit_name(int bit_index) noexcept;  // 0..6 → "input voltage" ...

// Protocol 2.0 ERROR field: bit 7 alert (read Hardware Error Status), bits 6:0 error number.
inline constexpr std::uint8_t kV2AlertBit = 0x80;
enum class V2ErrorNumber : std::uint8_t {
  none = 0,
  result_fail = 1,
  instruction = 2,
  crc = 3,
  data_range = 4,
  data_length = 5,
  data_limit = 6,
  access = 7,
};
const char* v2_error_number_name(std::uint8_t number) noexcept;

// "overheating|overload" for 1.0, "data range error, alert" for 2.0, "none" if clear.
std::string describe_status_error(Protocol protocol, std::uint8_t error);

// True when the error says the instruction was not executed (2.0 error numbers; 1.0 bits that
// reject a command: checksum, instruction, range, angle limit). Hardware bits (voltage,
// overheating, overload, 2.0 alert) only report a condition: the command may still have run.
bool status_rejects_instruction(Protocol protocol, std::uint8_t error) noexcept;

}  // namespace pointing::drivers::dynamixel
