#include "pil_board_hal.hpp"

#include "gpio.hpp"
#include "pins.hpp"
#include "regs.hpp"
#include "systick.hpp"
#include "usart1.hpp"
#include "usart2.hpp"

namespace omni_fw {
namespace stm32 {

namespace proto = omni::protocol;

void PilBoardHal::sendDuties(std::uint32_t tick) {
  proto::PlantDutiesMsg m;
  m.tick = tick;
  m.duty = duty_;
  proto::WireFrame w;
  if (!proto::encodeMessage(m, tx_seq_++, w)) return;
  const std::uint8_t delimiter = 0x00;  // a frame cut short before it cannot swallow this one
  usart2Write(&delimiter, 1);
  usart2Write(w.bytes.data(), w.size);
}

bool PilBoardHal::sensorsReadyFor(std::uint32_t tick) {
  const auto low = static_cast<std::uint8_t>(tick);
  std::uint8_t buf[32];
  for (std::size_t n; latched_tick_ != tick && (n = usart2Read(buf, sizeof buf)) > 0;) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!parser_.push(buf[i])) continue;
      const proto::Frame& f = parser_.frame();
      proto::PlantImuMsg imu;
      proto::PlantSensorsMsg m;
      if (proto::unpack(f, config_)) {
        have_config_ = true;
      } else if (proto::unpack(f, imu) && imu.tick_low == low) {
        imu_.accel = imu.accel_raw;
        imu_.gyro = imu.gyro_raw;
        imu_.mag = imu.mag_raw;
        imu_new_ = true;
      } else if (proto::unpack(f, m) && m.tick_low == low && latched_tick_ != tick) {
        for (std::size_t w = 0; w < motor_.size(); ++w)
          motor_[w] += static_cast<std::uint32_t>(static_cast<std::int32_t>(m.motor_delta[w]));
        for (std::size_t k = 0; k < follower_.size(); ++k)
          follower_[k] +=
              static_cast<std::uint32_t>(static_cast<std::int32_t>(m.follower_delta[k]));
        latched_tick_ = tick;
      } else {
        ++out_of_step_;  // for another tick (a repeat of the boot exchange), or not a plant frame
      }
    }
  }
  return latched_tick_ == tick;
}

std::uint32_t PilBoardHal::microseconds() {
  const std::uint32_t load = systick().LOAD + 1u;
  std::uint32_t ms, val;
  do {
    ms = systickMillis();
    val = systick().VAL;
  } while (ms != systickMillis());
  return ms * 1000u + ((load - 1u - val) * 1000u) / load;
}

ImuStatus PilBoardHal::readImu(ImuRaw& out) {
  if (!imu_new_) return ImuStatus::kNoNewSample;
  imu_new_ = false;
  out = imu_;
  return ImuStatus::kNewSample;
}

std::size_t PilBoardHal::uartRead(std::uint8_t* out, std::size_t capacity) {
  return usart1Read(out, capacity);
}

std::size_t PilBoardHal::uartWrite(const std::uint8_t* data, std::size_t size) {
  return usart1Write(data, size);
}

void PilBoardHal::setStatusLed(bool on) { pinWrite(kLed, on); }

}  // namespace stm32
}  // namespace omni_fw
