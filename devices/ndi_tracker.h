// Host client of an NDI Aurora over a serial line (docs/docs/DEVICES.md): INIT with serial-break
// reset recovery, COMM baud switch, port handles (PHSR/PINIT/PENA), TSTART, BX polling (TX as
// fallback), TSTOP. Not thread-safe: one thread owns a tracker.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "devices/ndi_protocol.h"
#include "devices/serial_port.h"

namespace tendril::devices {

struct NdiTrackerOptions {
  int baud = 115200;           // rate after COMM
  double init_timeout = 5.0;   // first INIT may take this long [s]
  double reset_timeout = 7.0;  // wait for RESET after a serial break [s]
  double reply_timeout = 0.1;  // any other reply [s]
  double comm_settle = 0.15;   // wait between OKAY to COMM and switching the host's rate [s]
  bool use_tx = false;         // poll TX:0801 instead of BX:0801
};

class NdiTracker {
 public:
  enum class PollResult { kFrame, kCorrupt, kDeviceError, kTimeout, kLinkDown };

  explicit NdiTracker(NdiTrackerOptions options = {}) : options_(options) {}
  ~NdiTracker() { Disconnect(); }

  // Opens `path` at 9600 baud and runs the whole startup up to TSTART. On failure *error names
  // the step and what the device answered.
  bool Connect(const std::string& path, std::string* error);
  // TSTOP and COMM:00000 (back to 9600) if connected, then closes the port.
  void Disconnect();
  bool connected() const { return port_.is_open(); }

  // One poll: BX:0801 (or TX:0801) and its reply. kFrame fills *frame; otherwise *detail says
  // what was received. kDeviceError sets *device_error to the ERRORxx code.
  PollResult Poll(NdiFrame* frame, std::string* detail, int* device_error);
  // After an ERRORxx to BX: TSTOP, TSTART again.
  bool RestartTracking(std::string* error);

  // Enabled port handles, ascending (tool index i is enabled_handles()[i]).
  const std::vector<uint8_t>& enabled_handles() const { return handles_; }
  // Startup transcript: one line per command and reply.
  const std::vector<std::string>& log() const { return log_; }
  uint64_t corrupt_replies() const { return assembler_.corrupt_items(); }
  // How much later than asked the longest wait for bytes that timed out returned, since the
  // last call: the thread was not running when its poll ended [s]; resets it.
  double TakeWaitOvershoot() {
    const double o = wait_overshoot_s_;
    wait_overshoot_s_ = 0;
    return o;
  }

  // Sends one command and waits for its ASCII reply body (CRC checked). False on timeout,
  // corruption or link loss, with *error naming the command and what came back.
  bool Command(const std::string& command, double timeout, std::string* reply, std::string* error);

 private:
  bool Init(std::string* error);
  bool SwitchBaud(std::string* error);
  bool SetUpTools(std::string* error);
  bool ExpectOkay(const std::string& command, std::string* error);
  // Waits up to `timeout` for the next assembled item; false on timeout or link loss.
  bool NextItem(double timeout, NdiStreamAssembler::Item* item, std::string* error,
                bool* link_down);
  std::string Where() const { return "tracker " + port_.path(); }

  NdiTrackerOptions options_;
  SerialPort port_;
  NdiStreamAssembler assembler_;
  std::vector<uint8_t> handles_;
  std::vector<std::string> log_;
  double wait_overshoot_s_ = 0;
};

}  // namespace tendril::devices
