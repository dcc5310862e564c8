// Three maxon EPOS4 on one serial line (the first one the USB gateway, the others behind it on
// CAN), written from the MAXON SERIAL V2 and CiA 402 descriptions alone, independent of the
// host client: object read/write, the controlword/statusword state machine, profile velocity
// mode, encoder positions from the physical arm. Faults can be switched while it runs.
#pragma once

#include <array>
#include <atomic>
#include <climits>
#include <cstdint>
#include <deque>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "devices/emulator/physical_arm.h"
#include "devices/emulator/pty.h"

namespace tendril::emulator {

struct Epos4Options {
  std::array<int, 3> node_ids = {1, 2, 3};
  double link_watchdog_s = 0.5;  // enabled drive with no request this long -> fault 0x8130
  // Line timing (docs/DEVICES.md, Timing): bytes take 10 bits at this rate each way (0: the
  // rate the client set on its end), and nodes behind the first one answer through its CAN
  // gateway, which adds `gateway_delay_s` to each of their replies.
  int baud = 0;
  double gateway_delay_s = 0.001;
  // reply-jitter: each reply is delayed by jitter_min_s..jitter_max_s with this probability,
  // never two within jitter_spacing_s (late replies on a USB-serial line come alone).
  double jitter_probability = 0.05;
  double jitter_min_s = 0.020, jitter_max_s = 0.040, jitter_spacing_s = 0.1;
  uint32_t seed = 1;  // the jitter's random sequence
};

class Epos4Emulator {
 public:
  Epos4Emulator(PhysicalArm* arm, Epos4Options options = {});
  ~Epos4Emulator();
  bool Start(std::string* error);
  void Stop();
  const std::string& path() const { return pty_.slave_path(); }

  void SetSilent(bool on) { silent_ = on; }
  // The line goes dead both ways: requests are not heard, queued replies are dropped.
  void SetLineSilent(bool on) { line_silent_ = on; }
  void SetJitter(bool on) { jitter_ = on; }
  // Latches a fault with `error_code` in drive `index` (0..2); the motor stops.
  void InjectFault(int index, uint16_t error_code) { inject_[index] = error_code; }

  uint64_t requests() const { return requests_; }
  // The error code (0x603F) of drive i, and the arm's tendons when the last request was heard.
  uint16_t error_code(int i) const { return error_code_[i]; }
  Vec3 tendons_at_last_request() const;
  uint64_t bad_frames() const { return bad_frames_; }
  uint64_t delayed_replies() const { return delayed_replies_; }
  // Motor setpoints as the drives apply them [rpm] (0 when not enabled in velocity mode).
  double applied_rpm(int i) const { return applied_rpm_[i]; }

 private:
  enum class State {
    kSwitchOnDisabled,
    kReadyToSwitchOn,
    kSwitchedOn,
    kEnabled,
    kQuickStop,
    kFaultReaction,  // quick stop on 0x6085 after an error, then kFault
    kFault
  };
  struct Drive {
    uint8_t node = 0;
    State state = State::kSwitchOnDisabled;
    uint16_t controlword = 0;
    int8_t mode = 0;
    int32_t target_rpm = 0;
    uint32_t max_rpm = 5000;
    uint32_t accel = 10000, decel = 10000, quick_stop_decel = 50000;
    uint16_t abort_option = 0;
    uint16_t error_code = 0;
    double last_request_s = 0;
    // Software position limit 0x607D [counts]; the defaults (the whole range) check nothing.
    int32_t min_limit = INT32_MIN, max_limit = INT32_MAX;
  };
  // Faults an enabled drive outside its software position limits (0x8A82, via quick stop), and
  // ends the fault reaction at standstill.
  void CheckLimits(int i, double counts, double rpm);

  void Run();
  void Receive(const uint8_t* buf, size_t n, double now);
  void OnFrame(uint8_t opcode, const std::vector<uint8_t>& data);
  // Object access; returns the CANopen abort code (0 = ok).
  uint32_t ReadObject(Drive* d, uint16_t index, uint8_t sub, uint32_t* value);
  uint32_t WriteObject(Drive* d, uint16_t index, uint8_t sub, uint32_t value);
  void Controlword(Drive* d, uint16_t cw);
  uint16_t Statusword(const Drive& d) const;
  void UpdateMotor(int i);
  void Respond(const std::vector<uint8_t>& data);
  // Replies leave in order, each when its bytes would have crossed the line.
  struct Reply {
    double due_s = 0;
    std::vector<uint8_t> bytes;
  };
  void SendDueReplies(double now);
  double ByteTime() const;

  PhysicalArm* arm_;
  Epos4Options options_;
  Pty pty_;
  std::thread thread_;
  std::atomic<bool> running_{false}, silent_{false}, line_silent_{false}, jitter_{false};
  std::atomic<uint64_t> delayed_replies_{0};
  std::array<std::atomic<double>, 3> applied_rpm_{};
  std::array<std::atomic<uint16_t>, 3> inject_{};
  std::atomic<uint64_t> requests_{0}, bad_frames_{0};
  std::array<std::atomic<uint16_t>, 3> error_code_{};
  mutable std::mutex heard_mu_;
  Vec3 heard_tendons_ = Vec3::Zero();

  // Owned by the emulator thread.
  std::array<Drive, 3> drives_{};
  std::vector<uint8_t> raw_;  // unstuffed bytes of the frame being received
  bool in_frame_ = false, dle_ = false;
  size_t frame_bytes_ = 0;   // bytes of the request being received, on the wire
  double frame_done_s_ = 0;  // when the last request was complete on the device side
  int frame_node_index_ = 0;
  std::deque<Reply> replies_;
  double line_free_s_ = 0;  // the reply direction is busy until then
  double last_delay_s_ = -1e9;
  std::mt19937 rng_;
};

}  // namespace tendril::emulator
