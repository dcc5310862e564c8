// Host client of maxon EPOS4 drives on one serial line (MAXON SERIAL V2, CiA 402): object
// read/write by node id, the enable / quick stop / fault reset sequences, profile velocity
// mode, and the unit conversions between tendons and motors. Not thread-safe: one thread owns
// a bus.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "core/model/robot_model.h"
#include "devices/msv2.h"
#include "devices/serial_port.h"

namespace tendril::devices {

// CiA 402 objects used here (docs/docs/DEVICES.md).
inline constexpr uint16_t kControlword = 0x6040;
inline constexpr uint16_t kStatusword = 0x6041;
inline constexpr uint16_t kModesOfOperation = 0x6060;
inline constexpr uint16_t kTargetVelocity = 0x60FF;
inline constexpr uint16_t kVelocityActual = 0x606C;
inline constexpr uint16_t kPositionActual = 0x6064;
inline constexpr uint16_t kProfileAcceleration = 0x6083;
inline constexpr uint16_t kProfileDeceleration = 0x6084;
inline constexpr uint16_t kQuickStopDeceleration = 0x6085;
inline constexpr uint16_t kMaxProfileVelocity = 0x607F;
inline constexpr uint16_t kAbortConnectionOption = 0x6007;
inline constexpr uint16_t kErrorCode = 0x603F;
// Software position limit: sub 1 min, sub 2 max position [counts]; an enabled drive whose
// position leaves the window faults with 0x8A82 after a quick stop (docs/DEVICES.md, Decisions:
// the position-limit window).
inline constexpr uint16_t kSoftwarePositionLimit = 0x607D;
inline constexpr uint8_t kMinPositionLimit = 1, kMaxPositionLimit = 2;
inline constexpr uint16_t kSoftwarePositionLimitError = 0x8A82;
inline constexpr int8_t kProfileVelocityMode = 3;

inline bool StatusEnabled(uint16_t sw) { return (sw & 0x6F) == 0x27; }
inline bool StatusQuickStop(uint16_t sw) { return (sw & 0x6F) == 0x07; }
// Fault, or fault reaction active (0x0F: the drive is quick-stopping on its way to fault).
inline bool StatusFault(uint16_t sw) { return (sw & 0x4F) == 0x08 || (sw & 0x4F) == 0x0F; }

// Tendon <-> motor units through gear ratio, pulley radius and encoder resolution.
double TendonMetersPerCount(const DriveConfig& d);
// Tendon speed [m/s] -> motor shaft speed [rpm] (the unit of 0x60FF), rounded.
int32_t TendonSpeedToRpm(const DriveConfig& d, double meters_per_second);
double RpmToTendonSpeed(const DriveConfig& d, double rpm);

class Epos4Bus {
 public:
  enum class Failure { kNone, kTimeout, kLink, kAbort, kMalformed };

  explicit Epos4Bus(double reply_timeout_s = 0.02) : timeout_s_(reply_timeout_s) {}
  bool Open(const std::string& path, int baud, std::string* error);
  void Close() { port_.Close(); }
  bool is_open() const { return port_.is_open(); }

  // One request and its reply. On failure *error names the node, object and what came back,
  // and failure() says which kind.
  bool Read(uint8_t node, uint16_t index, uint8_t sub, uint32_t* value, std::string* error);
  bool Write(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, std::string* error);
  Failure failure() const { return failure_; }

  // Profile velocity mode with the given limits, target 0, quick stop on host loss, then
  // shutdown -> switch on -> enable; a faulted drive gets a fault reset first.
  // With a position window set (SetPositionWindow), the software position limits (0x607D) are
  // put that far either side of the position actual before the drive is enabled.
  bool EnableVelocityMode(uint8_t node, uint32_t max_rpm, uint32_t accel_rpm_s, std::string* error);
  // Half width of the position-limit window the enable sequence sets [counts]; 0: none.
  void SetPositionWindow(int32_t half_counts) { window_counts_ = half_counts; }
  // Controlword quick stop (0x02): the drive decelerates on its quick stop ramp. Its reply is
  // awaited for at most `reply_wait_s` (0: the bus's reply timeout).
  bool QuickStop(uint8_t node, std::string* error, double reply_wait_s = 0);
  // Waits `seconds` and discards what arrives meanwhile: the late replies of requests that
  // timed out, which would otherwise be read as the replies of the next ones.
  void DiscardLateReplies(double seconds);
  // Rising edge of controlword bit 7.
  bool FaultReset(uint8_t node, std::string* error);
  bool Statusword(uint8_t node, uint16_t* sw, std::string* error);

  uint64_t transactions() const { return transactions_; }
  uint64_t corrupt_replies() const { return decoder_.corrupt_frames(); }
  // Replies that came after the reply timeout (discarded), and requests that got none within
  // the late window (docs/DEVICES.md, Timing).
  uint64_t late_replies() const { return late_replies_; }
  uint64_t lost_replies() const { return lost_replies_; }
  // A request without its reply is outstanding until the reply comes or this long after it
  // was sent; then the reply is taken to be lost [s].
  double late_window() const { return timeout_s_ + kLateMargin; }
  double reply_timeout() const { return timeout_s_; }
  // How much later than asked the longest wait for bytes that timed out returned, since the
  // last call: a thread that was not scheduled when its poll ended [s]; resets it. Only waits
  // that blocked count: a deadline that had already passed when the wait began is not a late
  // wake (docs/DEVICES.md, Timing: host stalls).
  double TakeWaitOvershoot() {
    const double o = wait_overshoot_s_;
    wait_overshoot_s_ = 0;
    return o;
  }
  static constexpr double kLateMargin = 0.025;
  // The next request is sent without first waiting out an outstanding one (quick stop: its
  // reply is not needed); DiscardLateReplies() clears the line afterwards.
  void SetUrgent(bool on) { urgent_ = on; }
  // A request that times out is sent again up to this many times (after its late reply has been
  // waited out): for the enable, re-arm and stop sequences, whose writes are idempotent. The
  // drive period's exchange uses none: there the budget decides (docs/DEVICES.md, Timing).
  void SetRetries(int n) { retries_ = n; }
  bool outstanding() const { return outstanding_; }
  // No reply is awaited past `limit` (the drive link's freshness budget): a request whose reply
  // has not come by then fails as a timeout and stays outstanding. Clock::time_point::max()
  // (the default): the reply timeout alone.
  void SetWaitLimit(std::chrono::steady_clock::time_point limit) { wait_limit_ = limit; }
  // Waits (at most until `until`) for the reply of a request that timed out; true when the line
  // is clear, i.e. no reply is outstanding any more.
  bool SettleOutstanding(std::chrono::steady_clock::time_point until);

 private:
  using Clock = std::chrono::steady_clock;
  bool Transact(uint8_t opcode, const std::vector<uint8_t>& data, Msv2Frame* reply,
                std::string* error);
  // Reads and decodes until a frame is complete or `deadline`; kNone on timeout.
  enum class Wait { kFrame, kNone, kCorrupt, kLink };
  Wait ReadFrame(Clock::time_point deadline, Msv2Frame* frame, std::string* error);
  std::string Name(uint8_t node, uint16_t index) const;
  // Software position limits window_counts_ either side of the position actual (none if 0).
  bool WindowAroundPosition(uint8_t node, std::string* error);

  double timeout_s_;
  SerialPort port_;
  Msv2Decoder decoder_;
  Failure failure_ = Failure::kNone;
  uint64_t transactions_ = 0;
  // MSV2 replies name neither node nor object: only their order says which request they answer.
  // After a timeout the request stays outstanding, and no other is sent until its reply has been
  // read (and discarded) or the late window has passed.
  bool outstanding_ = false;
  size_t outstanding_size_ = 0;  // data bytes of the reply it waits for (8 read, 4 write)
  Clock::time_point outstanding_until_{};
  bool urgent_ = false;
  int retries_ = 0;
  int32_t window_counts_ = 0;
  uint8_t rx_[64];  // bytes read from the port, decoded from rx_pos_ to rx_len_
  size_t rx_pos_ = 0, rx_len_ = 0;
  uint64_t late_replies_ = 0, lost_replies_ = 0;
  double wait_overshoot_s_ = 0;
  Clock::time_point wait_limit_ = Clock::time_point::max();
};

}  // namespace tendril::devices
