#include "devices/ndi_tracker.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace tendril::devices {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// COMM baud code of a rate (docs/docs/DEVICES.md).
char BaudCode(int baud) {
  switch (baud) {
    case 9600:
      return '0';
    case 19200:
      return '2';
    case 38400:
      return '3';
    case 57600:
      return '4';
    case 115200:
      return '5';
    case 921600:
      return '6';
    case 230400:
      return 'A';
    default:
      return 0;
  }
}

}  // namespace

bool NdiTracker::NextItem(double timeout, NdiStreamAssembler::Item* item, std::string* error,
                          bool* link_down) {
  *link_down = false;
  const auto t0 = Clock::now();
  uint8_t buf[512];
  while (!assembler_.Next(item)) {
    const double left = timeout - Since(t0);
    if (left <= 0) {
      *error =
          Where() + ": no reply within " + std::to_string(static_cast<int>(timeout * 1000)) + " ms";
      return false;
    }
    const int wait_ms = std::max(1, static_cast<int>(left * 1000));
    const auto wait_start = Clock::now();
    const int n = port_.Read(buf, sizeof buf, wait_ms, error);
    if (n == 0) wait_overshoot_s_ = std::max(wait_overshoot_s_, Since(wait_start) - wait_ms * 1e-3);
    if (n < 0) {
      *link_down = true;
      return false;
    }
    assembler_.Feed(buf, static_cast<size_t>(n));
  }
  return true;
}

bool NdiTracker::Command(const std::string& command, double timeout, std::string* reply,
                         std::string* error) {
  if (!port_.Write(NdiFrameCommand(command), error)) return false;
  NdiStreamAssembler::Item item;
  bool link_down = false;
  if (!NextItem(timeout, &item, error, &link_down)) {
    *error = command + ": " + *error;
    log_.push_back(command + " -> (" + *error + ")");
    return false;
  }
  if (item.kind != NdiStreamAssembler::Kind::kAscii) {
    *error =
        Where() + ": " + command + ": " +
        (item.kind == NdiStreamAssembler::Kind::kBinary ? "unexpected binary reply" : item.text);
    log_.push_back(command + " -> (" + *error + ")");
    return false;
  }
  *reply = item.text;
  log_.push_back(command + " -> " + *reply);
  return true;
}

bool NdiTracker::ExpectOkay(const std::string& command, std::string* error) {
  std::string reply;
  if (!Command(command, options_.reply_timeout, &reply, error)) return false;
  // PINIT/PENA may answer WARNING: the handle is usable (docs/docs/DEVICES.md).
  if (reply == "OKAY" || reply.rfind("WARNING", 0) == 0) return true;
  const int code = NdiErrorCode(reply);
  *error = Where() + ": " + command + " answered '" + reply + "'" +
           (code >= 0 ? std::string(" (") + NdiErrorText(code) + ")" : "");
  return false;
}

bool NdiTracker::Init(std::string* error) {
  std::string reply;
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (Command("INIT:", options_.init_timeout, &reply, error)) {
      if (reply == "OKAY") return true;
      if (reply != "RESET") {
        *error = Where() + ": INIT answered '" + reply + "'";
        return false;
      }
      continue;  // the device rebooted (it announces RESET): INIT again
    }
    // No answer: the device may be at another rate or hung. A serial break resets it to
    // 9600 baud; it then sends RESET.
    log_.push_back("serial break");
    port_.SetBaud(9600, error);
    port_.Flush();
    assembler_.Clear();
    if (!port_.SendBreak(error)) return false;
    NdiStreamAssembler::Item item;
    bool link_down = false;
    if (!NextItem(options_.reset_timeout, &item, error, &link_down)) {
      *error = Where() + ": no RESET after serial break: " + *error;
      return false;
    }
    log_.push_back("(after break) -> " + item.text);
  }
  *error = Where() + ": INIT failed three times, last reply '" + reply + "'";
  return false;
}

bool NdiTracker::SwitchBaud(std::string* error) {
  if (options_.baud == 9600) return true;
  const char code = BaudCode(options_.baud);
  if (code == 0) {
    *error = Where() + ": baud rate " + std::to_string(options_.baud) + " has no COMM code";
    return false;
  }
  // The device answers at the old rate, then switches.
  if (!ExpectOkay(std::string("COMM:") + code + "0000", error)) return false;
  std::this_thread::sleep_for(std::chrono::duration<double>(options_.comm_settle));
  return port_.SetBaud(options_.baud, error);
}

bool NdiTracker::SetUpTools(std::string* error) {
  std::string reply;
  std::vector<uint8_t> hs;
  // Free handles the device wants freed, initialize (repeat until none left), enable.
  if (!Command("PHSR:01", options_.reply_timeout, &reply, error)) return false;
  if (!NdiParsePhsr(reply, &hs, error)) return false;
  for (uint8_t h : hs) {
    if (!ExpectOkay("PHF:" + Hex4(h).substr(2), error)) return false;
  }
  for (int round = 0; round < 4; ++round) {
    if (!Command("PHSR:02", options_.reply_timeout, &reply, error)) return false;
    if (!NdiParsePhsr(reply, &hs, error)) return false;
    if (hs.empty()) break;
    for (uint8_t h : hs) {
      if (!ExpectOkay("PINIT:" + Hex4(h).substr(2), error)) return false;
    }
  }
  if (!Command("PHSR:03", options_.reply_timeout, &reply, error)) return false;
  if (!NdiParsePhsr(reply, &hs, error)) return false;
  for (uint8_t h : hs) {
    if (!ExpectOkay("PENA:" + Hex4(h).substr(2) + "D", error)) return false;
  }
  if (!Command("PHSR:04", options_.reply_timeout, &reply, error)) return false;
  if (!NdiParsePhsr(reply, &handles_, error)) return false;
  std::sort(handles_.begin(), handles_.end());
  if (handles_.empty()) {
    *error = Where() + ": no tool enabled (PHSR:04 answered '" + reply + "')";
    return false;
  }
  return true;
}

bool NdiTracker::Connect(const std::string& path, std::string* error) {
  Disconnect();
  log_.clear();
  assembler_.Clear();
  handles_.clear();
  if (!port_.Open(path, 9600, error)) return false;
  if (Init(error) && SwitchBaud(error) && SetUpTools(error) && ExpectOkay("TSTART:", error)) {
    return true;
  }
  port_.Close();
  return false;
}

void NdiTracker::Disconnect() {
  if (!port_.is_open()) return;
  std::string error, reply;
  Command("TSTOP:", options_.reply_timeout, &reply, &error);
  if (port_.baud() != 9600 && Command("COMM:00000", options_.reply_timeout, &reply, &error)) {
    std::this_thread::sleep_for(std::chrono::duration<double>(options_.comm_settle));
  }
  port_.Close();
}

bool NdiTracker::RestartTracking(std::string* error) {
  port_.Flush();
  assembler_.Clear();
  std::string reply;
  Command("TSTOP:", options_.reply_timeout, &reply, error);
  return ExpectOkay("TSTART:", error);
}

NdiTracker::PollResult NdiTracker::Poll(NdiFrame* frame, std::string* detail, int* device_error) {
  *device_error = -1;
  if (!port_.is_open()) {
    *detail = "tracker: not connected";
    return PollResult::kLinkDown;
  }
  const char* command = options_.use_tx ? "TX:0801" : "BX:0801";
  if (!port_.Write(NdiFrameCommand(command), detail)) return PollResult::kLinkDown;
  NdiStreamAssembler::Item item;
  bool link_down = false;
  if (!NextItem(options_.reply_timeout, &item, detail, &link_down)) {
    if (link_down) return PollResult::kLinkDown;
    // A late reply would be taken for the next one: start clean.
    port_.Flush();
    assembler_.Clear();
    return PollResult::kTimeout;
  }
  using Kind = NdiStreamAssembler::Kind;
  if (item.kind == Kind::kCorrupt) {
    *detail = Where() + ": " + item.text;
    port_.Flush();
    assembler_.Clear();
    return PollResult::kCorrupt;
  }
  if (item.kind == Kind::kAscii) {
    const int code = NdiErrorCode(item.text);
    if (code >= 0) {
      *device_error = code;
      *detail =
          Where() + ": " + command + " answered " + item.text + " (" + NdiErrorText(code) + ")";
      return PollResult::kDeviceError;
    }
    if (options_.use_tx) {
      if (NdiParseTx(item.text, frame, detail)) return PollResult::kFrame;
      *detail = Where() + ": " + *detail;
      return PollResult::kCorrupt;
    }
    *detail = Where() + ": BX answered with text '" + item.text + "'";
    return PollResult::kCorrupt;
  }
  if (!NdiParseBxBody(item.bx.data(), item.bx.size(), frame, detail)) {
    *detail = Where() + ": " + *detail;
    return PollResult::kCorrupt;
  }
  return PollResult::kFrame;
}

}  // namespace tendril::devices
