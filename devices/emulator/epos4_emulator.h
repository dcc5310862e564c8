// Three maxon EPOS4 on one serial line (the first one the USB gateway, the others behind it on
// CAN), written from the MAXON SERIAL V2 and CiA 402 descriptions alone, independent of the
// host client: object read/write, the controlword/statusword state machine, profile velocity
// mode, encoder positions from the physical arm. Faults can be switched while it runs.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "devices/emulator/physical_arm.h"
#include "devices/emulator/pty.h"

namespace tendril::emulator {

struct Epos4Options {
  std::array<int, 3> node_ids = {1, 2, 3};
  double link_watchdog_s = 0.5;  // enabled drive with no request this long -> fault 0x8130
};

class Epos4Emulator {
 public:
  Epos4Emulator(PhysicalArm* arm, Epos4Options options = {});
  ~Epos4Emulator();
  bool Start(std::string* error);
  void Stop();
  const std::string& path() const { return pty_.slave_path(); }

  void SetSilent(bool on) { silent_ = on; }
  // Latches a fault with `error_code` in drive `index` (0..2); the motor stops.
  void InjectFault(int index, uint16_t error_code) { inject_[index] = error_code; }

  uint64_t requests() const { return requests_; }
  uint64_t bad_frames() const { return bad_frames_; }

 private:
  enum class State {
    kSwitchOnDisabled,
    kReadyToSwitchOn,
    kSwitchedOn,
    kEnabled,
    kQuickStop,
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
  };

  void Run();
  void OnFrame(uint8_t opcode, const std::vector<uint8_t>& data);
  // Object access; returns the CANopen abort code (0 = ok).
  uint32_t ReadObject(Drive* d, uint16_t index, uint8_t sub, uint32_t* value);
  uint32_t WriteObject(Drive* d, uint16_t index, uint8_t sub, uint32_t value);
  void Controlword(Drive* d, uint16_t cw);
  uint16_t Statusword(const Drive& d) const;
  void UpdateMotor(int i);
  void Respond(const std::vector<uint8_t>& data);

  PhysicalArm* arm_;
  Epos4Options options_;
  Pty pty_;
  std::thread thread_;
  std::atomic<bool> running_{false}, silent_{false};
  std::array<std::atomic<uint16_t>, 3> inject_{};
  std::atomic<uint64_t> requests_{0}, bad_frames_{0};

  // Owned by the emulator thread.
  std::array<Drive, 3> drives_{};
  std::vector<uint8_t> raw_;  // unstuffed bytes of the frame being received
  bool in_frame_ = false, dle_ = false;
};

}  // namespace tendril::emulator
