// An NDI Aurora on a pseudo-terminal, written from the Combined API description alone (no code
// shared with the host client): INIT, COMM baud switching, PHSR/PINIT/PENA, TSTART/TSTOP, BX
// and TX, for two 5-DOF coils (tip and obstacle) measured ~40 Hz from the physical arm with
// noise and latency. Faults can be switched on and off while it runs.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "devices/emulator/physical_arm.h"
#include "devices/emulator/pty.h"

namespace tendril::emulator {

struct AuroraOptions {
  double frame_rate_hz = 40;
  double latency_s = 0.008;        // pose in a frame is this old when the frame appears
  double noise_mm = 0.05;          // position noise (1 sigma)
  bool ignore_first_init = false;  // models a device that needs a serial break (see .cc)
  uint32_t seed = 7;
  // Line timing (docs/DEVICES.md, Timing): replies take 10 bits per byte at the current rate;
  // under reply-jitter each one is delayed by 20-40 ms with this probability, never two within
  // 100 ms. Off by default: the late replies seen were on the drive line, and 40 ms more on the
  // tracker line sits at the 90 ms frame-age limit.
  bool paced = true;
  double jitter_probability = 0;
};

class AuroraEmulator {
 public:
  AuroraEmulator(PhysicalArm* arm, AuroraOptions options = {});
  ~AuroraEmulator();
  bool Start(std::string* error);
  void Stop();
  const std::string& path() const { return pty_.slave_path(); }

  void SetUnplugged(bool on) { unplugged_ = on; }
  void SetCrcErrors(bool on) { crc_errors_ = on; }
  void SetStaleFrames(bool on) { stale_ = on; }
  void SetErrorReply(bool on) { error_reply_ = on; }
  void SetObstacleMissing(bool on) { obstacle_missing_ = on; }
  void SetJitter(bool on) { jitter_ = on; }

  uint64_t frames_served() const { return frames_served_; }
  uint64_t commands() const { return commands_; }
  int baud() const { return baud_; }

 private:
  struct Handle {
    uint8_t id;
    bool initialized = false;
    bool enabled = false;
  };
  struct Measurement {
    double valid_after_s = 0;  // emulator time at which this frame is reported
    uint32_t frame = 0;
    double tip_mm[3] = {0, 0, 0};
    double tip_q[4] = {1, 0, 0, 0};
    double obstacle_mm[3] = {0, 0, 0};
    double obstacle_q[4] = {1, 0, 0, 0};
  };

  void Run();
  void Measure(double now);
  void MeasureIfDue(double now);
  void HandleLine(const std::string& line);
  std::string Execute(const std::string& name, const std::string& params);
  void Reply(const std::string& body);
  // Writes a reply when its bytes would have crossed the line (and a jitter delay, if on).
  void Send(const uint8_t* data, size_t size);
  std::vector<uint8_t> BuildBx(const Measurement& m) const;
  std::string BuildTx(const Measurement& m) const;

  PhysicalArm* arm_;
  AuroraOptions options_;
  Pty pty_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> unplugged_{false}, crc_errors_{false}, stale_{false}, error_reply_{false},
      obstacle_missing_{false}, jitter_{false};
  std::atomic<uint64_t> frames_served_{0}, commands_{0};
  std::atomic<int> baud_{9600};

  // Owned by the emulator thread.
  std::string line_;
  bool initialized_ = false;
  bool tracking_ = false;
  bool init_ignored_ = false;
  double reset_at_s_ = -1;
  std::vector<Handle> handles_;
  uint32_t frame_counter_ = 0;
  double next_frame_s_ = 0;
  std::vector<Measurement> pipeline_;  // measured, not yet visible (latency)
  Measurement current_;                // what BX/TX report
  std::mt19937 rng_;
  std::mt19937 jitter_rng_;  // apart from the noise's, so jitter leaves the poses unchanged
  double last_delay_s_ = -1e9;
};

}  // namespace tendril::emulator
