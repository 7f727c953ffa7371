#pragma once
// MX-28 control-table items used by the driver and by the fake servo (they share this header,
// never logic). Protocol 1.0 firmware: HARDWARE.md §6.2 (e-Manual "MX-28T/R/AT/AR");
// MX-28(2.0) firmware: HARDWARE.md §6.3 (e-Manual "MX-28(2.0)").
#include <cstdint>

namespace pointing::drivers::dynamixel::mx28 {

struct Item {
  std::uint16_t address;
  std::uint8_t size;  // bytes, little-endian
};

inline constexpr double kCountsPerRev = 4096.0;  // 12-bit absolute encoder, 0.088°/count (§6.1)

namespace p1 {
inline constexpr std::uint16_t kModelNumber = 29;  // MX-28 on Protocol 1.0
inline constexpr Item model_number{0, 2};
inline constexpr Item firmware_version{2, 1};
inline constexpr Item id{3, 1};
inline constexpr Item baud_rate{4, 1};
inline constexpr Item return_delay_time{5, 1};  // × 2 µs, default 250
inline constexpr Item cw_angle_limit{6, 2};
inline constexpr Item ccw_angle_limit{8, 2};
inline constexpr Item temperature_limit{11, 1};
inline constexpr Item min_voltage_limit{12, 1};
inline constexpr Item max_voltage_limit{13, 1};
inline constexpr Item max_torque{14, 2};
inline constexpr Item status_return_level{16, 1};
inline constexpr Item alarm_led{17, 1};
inline constexpr Item shutdown{18, 1};
inline constexpr Item torque_enable{24, 1};
inline constexpr Item led{25, 1};
inline constexpr Item goal_position{30, 2};
inline constexpr Item moving_speed{32, 2};
inline constexpr Item torque_limit{34, 2};
inline constexpr Item present_position{36, 2};
inline constexpr Item present_speed{38, 2};
inline constexpr Item present_load{40, 2};
inline constexpr Item present_voltage{42, 1};
inline constexpr Item present_temperature{43, 1};
inline constexpr Item registered{44, 1};
inline constexpr Item moving{46, 1};
inline constexpr std::uint16_t kControlTableBytes = 74;  // through Goal Acceleration (73)

// Present position .. present temperature: one contiguous 8-byte read (36..43).
inline constexpr Item state_block{36, 8};

// Operating mode is the angle-limit pair (§6.2 table).
inline constexpr std::uint16_t kAngleLimitMax = 4095;
inline constexpr std::uint16_t kMultiTurnLimit = 4095;  // CW = CCW = 4095 → multi-turn
inline constexpr std::int32_t kMultiTurnGoalMin = -28672;
inline constexpr std::int32_t kMultiTurnGoalMax = 28672;
inline constexpr double kSpeedRpmPerUnit = 0.114;  // Moving/Present Speed, §6.2
inline constexpr std::uint16_t kSpeedMagnitudeMax = 1023;
inline constexpr std::uint16_t kDirectionBit = 0x400;  // bit 10: 1 = CW (speed and load)
inline constexpr double kLoadFracPerUnit = 0.001;      // ≈0.1 % of max torque per unit
inline constexpr double kVoltsPerUnit = 0.1;
}  // namespace p1

namespace p2 {
inline constexpr std::uint16_t kModelNumber = 30;  // MX-28(2.0)
inline constexpr Item model_number{0, 2};
inline constexpr Item firmware_version{6, 1};
inline constexpr Item id{7, 1};
inline constexpr Item baud_rate{8, 1};
inline constexpr Item return_delay_time{9, 1};
inline constexpr Item drive_mode{10, 1};
inline constexpr Item operating_mode{11, 1};
inline constexpr Item velocity_limit{44, 4};
inline constexpr Item max_position_limit{48, 4};
inline constexpr Item min_position_limit{52, 4};
inline constexpr Item torque_enable{64, 1};  // 1 also locks the EEPROM area (< 64)
inline constexpr Item led{65, 1};
inline constexpr Item status_return_level{68, 1};
inline constexpr Item hardware_error_status{70, 1};
// Control-loop gains (RAM; factory Velocity I/P 1920/100, Position D/I/P 0/0/850, HARDWARE.md §6.3).
inline constexpr Item velocity_i_gain{76, 2};
inline constexpr Item velocity_p_gain{78, 2};
inline constexpr Item position_d_gain{80, 2};
inline constexpr Item position_i_gain{82, 2};
inline constexpr Item position_p_gain{84, 2};
inline constexpr std::uint32_t kPositionGainMax = 16383;
inline constexpr int kFactoryPositionDGain = 0;
inline constexpr int kFactoryPositionIGain = 0;
inline constexpr int kFactoryPositionPGain = 850;
inline constexpr Item goal_pwm{100, 2};
inline constexpr Item goal_velocity{104, 4};
inline constexpr Item goal_position{116, 4};
inline constexpr Item moving{122, 1};
inline constexpr Item present_load{126, 2};
inline constexpr Item present_velocity{128, 4};
inline constexpr Item present_position{132, 4};
inline constexpr Item present_input_voltage{144, 2};
inline constexpr Item present_temperature{146, 1};
inline constexpr std::uint16_t kControlTableBytes = 147;
inline constexpr std::uint16_t kEepromEnd = 64;

// Present load .. present temperature: one contiguous 21-byte read (126..146).
inline constexpr Item state_block{126, 21};

enum class OperatingMode : std::uint8_t { velocity = 1, position = 3, extended_position = 4, pwm = 16 };
inline constexpr double kVelocityRpmPerUnit = 0.229;  // 0.0239691227 rad/s (SDK), §6.3
inline constexpr std::int32_t kVelocityLimitDefault = 380;
inline constexpr std::int32_t kExtendedPositionMax = 1'048'575;  // ±256 rev × 4096
inline constexpr double kLoadFracPerUnit = 0.001;
inline constexpr double kVoltsPerUnit = 0.1;
}  // namespace p2

}  // namespace pointing::drivers::dynamixel::mx28
