// i2c_bench: cost of one MPU-9150 sample read (15-byte burst INT_STATUS..GYRO_ZOUT_L + scaling
// to SI) through the socket transport to a fake chip served from another thread, and through
// the in-process fake bus for comparison. Reported as time per sample.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <thread>

#include "daemon/common/mono_clock.hpp"
#include "drivers/i2c/mpu9150/mpu9150.hpp"
#include "drivers/i2c/socket_i2c.hpp"
#include "tests/fakes/i2c/fake_i2c_bus.hpp"
#include "tests/fakes/i2c/fake_mpu9150.hpp"
#include "tests/fakes/i2c/i2c_socket_server.hpp"

namespace {

using namespace pointing;
using namespace pointing::drivers::i2c;

void configure(I2cBus& bus, Mpu9150Config cfg) {
  Mpu9150 drv(bus, cfg);
  if (!drv.start()) return;
  const std::int64_t end = mono_now_ns() + 300'000'000;
  while (drv.state() != DriverState::running && mono_now_ns() < end) {
    drv.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void burst_and_scale(benchmark::State& state, I2cBus& bus) {
  Mpu9150Config cfg;
  cfg.sample_rate_hz = 1000;
  configure(bus, cfg);
  const auto settings = *mpu9150_settings(cfg);
  std::array<std::uint8_t, 15> buf{};
  for (auto _ : state) {
    const auto st = read_regs(bus, cfg.address, mpu9150::reg(mpu9150::Register::INT_STATUS), buf);
    if (!st) {
      state.SkipWithError("transaction failed");
      break;
    }
    ImuSample s =
        mpu9150_decode(std::span<const std::uint8_t, 14>(buf.data() + 1, 14), settings, mono_now_ns());
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Mpu9150BurstScale_Socket(benchmark::State& state) {
  fakes::i2c::FakeI2cBus fake_bus;
  fakes::i2c::FakeMpu9150 chip{mono_now_ns};
  fake_bus.attach(chip);
  fakes::i2c::I2cSocketServer server("/tmp/pointing-i2c-bench-" + std::to_string(::getpid()) + ".sock",
                                     fake_bus);
  server.start();
  auto bus = SocketI2c::connect(server.path());
  if (!bus) {
    state.SkipWithError("connect failed");
    return;
  }
  burst_and_scale(state, **bus);
  server.stop();
}
BENCHMARK(BM_Mpu9150BurstScale_Socket)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_Mpu9150BurstScale_InProcess(benchmark::State& state) {
  fakes::i2c::FakeI2cBus fake_bus;
  fakes::i2c::FakeMpu9150 chip{mono_now_ns};
  fake_bus.attach(chip);
  burst_and_scale(state, fake_bus);
}
BENCHMARK(BM_Mpu9150BurstScale_InProcess)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
