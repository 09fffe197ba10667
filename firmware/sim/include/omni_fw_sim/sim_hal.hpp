/// @file sim_hal.hpp
/// @brief The simulated board: omni_fw::Hal over plain state that the
///        simulator writes (encoder registers, IMU readings, clock) and reads
///        (motor commands), plus a host-side UART. With it the firmware core
///        runs unchanged inside omni::sim::SimRobot and `omni mcu-emulator`
///        (software in the loop). No Bullet here: omni::sim::Sitl connects it
///        to the plant.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>

#include "omni_fw/hal.hpp"
#include "omni_io/robot_io.hpp"

namespace omni_fw {

/// Where the simulated UART's transmitter puts bytes (the emulator's pty at
/// its line rate). Returns how many it took, as a UART data register would.
class UartSink {
 public:
  virtual std::size_t write(const std::uint8_t* data, std::size_t size) = 0;

 protected:
  ~UartSink() = default;
};

/// Rounds and saturates a reading to the IMU's register units (the LSBs of
/// docs/serial_protocol.md: MPU-9250 at FS_SEL 0 / AFS_SEL 1, AK8963 16-bit),
/// as the sensor's ADC does.
ImuRaw imuToRegisters(const omni::ImuReading& reading);

class SimHal final : public Hal {
 public:
  // --- the simulator's side ------------------------------------------------------
  /// Counter registers (low 32 bits of the plant's counts).
  void setMotorCounter(int wheel, std::uint32_t value) {
    motor_[static_cast<std::size_t>(wheel)] = value;
  }
  void setFollowerCounter(int follower, std::uint32_t value) {
    follower_[static_cast<std::size_t>(follower)] = value;
  }
  /// A new IMU reading (returned once by readImu).
  void setImuSample(const ImuRaw& sample) {
    imu_ = sample;
    imu_new_ = true;
  }
  /// The IMU stops answering (true) or answers again (false).
  void setImuFault(bool fault) { imu_fault_ = fault; }
  /// Board fault bits to report (omni_protocol/faults.hpp bits 0..9), for
  /// tests and `omni mcu-emulator --board-faults`; 0 by default.
  void injectBoardFaults(std::uint32_t bits) { board_faults_ = bits; }
  void setMicroseconds(std::uint32_t us) { now_us_ = us; }
  /// H-bridge output of wheel i as a voltage [V] for a supply of `supply_v`.
  double motorVoltage(int wheel, double supply_v) const;
  const MotorCommand& motorCommand(int wheel) const {
    return cmd_[static_cast<std::size_t>(wheel)];
  }
  /// Bytes arriving on the UART's RX pin.
  void receive(const std::uint8_t* data, std::size_t size) {
    rx_.insert(rx_.end(), data, data + size);
  }
  /// The UART's RX FIFO is lost at an MCU reset.
  void clearReceive() { rx_.clear(); }
  /// Transmitted bytes go here; without a sink they are taken and dropped.
  void setUartSink(UartSink* sink) { sink_ = sink; }
  std::uint64_t watchdogKicks() const { return kicks_; }
  bool statusLed() const { return led_; }

  // --- Hal -------------------------------------------------------------------------
  std::uint32_t microseconds() override { return now_us_; }
  std::uint32_t motorCounter(int wheel) override { return motor_[static_cast<std::size_t>(wheel)]; }
  std::uint32_t followerCounter(int follower) override {
    return follower_[static_cast<std::size_t>(follower)];
  }
  ImuStatus readImu(ImuRaw& out) override;
  void setMotor(int wheel, const MotorCommand& command) override {
    cmd_[static_cast<std::size_t>(wheel)] = command;
  }
  std::size_t uartRead(std::uint8_t* out, std::size_t capacity) override;
  std::size_t uartWrite(const std::uint8_t* data, std::size_t size) override {
    return sink_ ? sink_->write(data, size) : size;
  }
  void kickWatchdog() override { ++kicks_; }
  void setStatusLed(bool on) override { led_ = on; }
  std::uint32_t boardFaults() override { return board_faults_; }

 private:
  std::array<std::uint32_t, kNumMotors> motor_{};
  std::array<std::uint32_t, kNumFollowers> follower_{};
  std::array<MotorCommand, kNumMotors> cmd_{};
  ImuRaw imu_{};
  bool imu_new_ = false;
  bool imu_fault_ = false;
  std::uint32_t now_us_ = 0;
  std::deque<std::uint8_t> rx_;
  UartSink* sink_ = nullptr;
  std::uint64_t kicks_ = 0;
  bool led_ = false;
  std::uint32_t board_faults_ = 0;
};

}  // namespace omni_fw
