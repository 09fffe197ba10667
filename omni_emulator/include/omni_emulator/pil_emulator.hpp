/// @file pil_emulator.hpp
/// @brief Processor in the loop (`omni mcu-emulator --firmware ELF`): the
///        real ARM image (omni_firmware_pil.elf) in QEMU, its USART1 the
///        host's pty, its USART2 the plant link to the Bullet plant (the
///        SITL emulator's omni::sim::Plant, driven by the MCU's duties
///        instead of the host-side firmware core). docs/firmware.md,
///        "Processor in the loop".
///
/// Lock-step: each PLANT_DUTIES(n) frame applies its duties for one tick of
/// physics, then PLANT_IMU (when the plant's IMU has a new reading) and
/// PLANT_SENSORS(n + 1) go back; the image runs tick n + 1 only once they
/// are in. The plant is paced to at most --speed times real time; when QEMU
/// (or this process) is slower, plant and MCU time run slower together.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "omni_emulator/options.hpp"
#include "omni_emulator/qemu_process.hpp"
#include "omni_emulator/truth_writer.hpp"
#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"
#include "omni_sim/plant.hpp"
#include "omni_sim/sim_config.hpp"

namespace omni {
namespace sim {

/// Refuses (std::runtime_error naming them) the options a PIL run cannot
/// honour: the host link is QEMU's USART1, not an emulated line, and the
/// watchdog and telemetry period are compiled into the image.
void checkPilOptions(const EmulatorOptions& o);

class PilEmulator {
 public:
  explicit PilEmulator(const EmulatorOptions& options);
  ~PilEmulator();
  PilEmulator(const PilEmulator&) = delete;
  PilEmulator& operator=(const PilEmulator&) = delete;

  /// The host link: QEMU's USART1 pty.
  const std::string& ptyPath() const { return qemu_->hostPty(); }
  /// Runs until `stop`, --duration of plant time or QEMU's exit; returns an exit code.
  int run(const std::atomic<bool>& stop);
  /// Stops QEMU, then lets the plant come to rest with the bridges off (at
  /// most 2 s of plant time), so that the final truth line stands still.
  void stopWheels();

  /// Plant ticks run and exchanges out of step (for --verbose and the docs).
  std::uint64_t ticks() const { return tick_; }

 private:
  using Clock = std::chrono::steady_clock;

  void onDuties(const protocol::PlantDutiesMsg& m);
  void stepPlant(const std::array<float, 4>& duty);
  void sendSensors();
  void pace();
  TruthRecord truthRecord() const;

  EmulatorOptions o_;
  SimConfig cfg_;
  Plant plant_;
  int steps_per_tick_ = 1;
  std::unique_ptr<TruthWriter> truth_;
  std::unique_ptr<QemuProcess> qemu_;
  int fd_ = -1;  // the plant link (QEMU's USART2 pty)
  protocol::FrameParser parser_;
  protocol::PlantConfigMsg config_{};
  std::uint16_t tx_seq_ = 0;

  std::uint64_t tick_ = 0;      // plant ticks run (1 ms each)
  std::uint32_t expected_ = 0;  // the PLANT_DUTIES tick the plant waits for
  std::array<std::int64_t, 4> motor_sent_{};
  std::array<std::int64_t, 3> follower_sent_{};
  protocol::PlantSensorsMsg last_sensors_{};
  bool imu_pending_ = false;
  ImuReading imu_{};
  protocol::PlantImuMsg last_imu_{};
  bool last_had_imu_ = false;
  std::uint64_t out_of_step_ = 0, boots_ = 0;
  double last_truth_t_ = -1.0;
  Clock::time_point start_{};
};

/// runMcuEmulator() for --firmware: the pty is QEMU's USART1.
int runPilEmulator(const EmulatorOptions& options, const std::atomic<bool>& stop,
                   const std::function<void(const std::string&)>& on_ready);

}  // namespace sim
}  // namespace omni
