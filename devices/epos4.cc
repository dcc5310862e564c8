#include "devices/epos4.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace tendril::devices {
namespace {

using Clock = std::chrono::steady_clock;

std::string Hex(uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

}  // namespace

double TendonMetersPerCount(const DriveConfig& d) {
  return 2 * M_PI * d.pulley_radius / (d.counts_per_turn * d.gear_ratio);
}

int32_t TendonSpeedToRpm(const DriveConfig& d, double v) {
  const double rpm = v / (2 * M_PI * d.pulley_radius) * 60.0 * d.gear_ratio;
  return static_cast<int32_t>(std::lround(rpm));
}

double RpmToTendonSpeed(const DriveConfig& d, double rpm) {
  return rpm / 60.0 / d.gear_ratio * 2 * M_PI * d.pulley_radius;
}

bool Epos4Bus::Open(const std::string& path, int baud, std::string* error) {
  decoder_.Reset();
  rx_len_ = rx_pos_ = 0;
  outstanding_ = false;
  return port_.Open(path, baud, error);
}

std::string Epos4Bus::Name(uint8_t node, uint16_t index) const {
  return "EPOS4 node " + std::to_string(node) + " on " + port_.path() + ", object " + Hex(index, 4);
}

Epos4Bus::Wait Epos4Bus::ReadFrame(Clock::time_point deadline, Msv2Frame* frame,
                                   std::string* error) {
  uint8_t buf[64];
  while (true) {
    // Bytes read but not yet decoded first: what follows a frame belongs to the next one.
    if (rx_pos_ < rx_len_) {
      size_t used = 0;
      std::string why;
      const auto r = decoder_.Feed(rx_ + rx_pos_, rx_len_ - rx_pos_, &used, frame, &why);
      rx_pos_ += used;
      if (r == Msv2Decoder::Result::kCorrupt) {
        *error = "corrupt reply: " + why;
        return Wait::kCorrupt;
      }
      if (r == Msv2Decoder::Result::kFrame) return Wait::kFrame;
      continue;
    }
    const auto wait_start = Clock::now();
    const auto left = std::chrono::duration<double>(deadline - wait_start).count();
    if (left <= 0) return Wait::kNone;
    const int wait_ms = std::max(1, static_cast<int>(left * 1000));
    const int n = port_.Read(buf, sizeof buf, wait_ms, error);
    if (n == 0) {
      // Timed out: it should have returned after wait_ms; later is the thread not running.
      const double waited = std::chrono::duration<double>(Clock::now() - wait_start).count();
      wait_overshoot_s_ = std::max(wait_overshoot_s_, waited - wait_ms * 1e-3);
    }
    if (n < 0) return Wait::kLink;
    std::copy(buf, buf + n, rx_);
    rx_pos_ = 0;
    rx_len_ = static_cast<size_t>(n);
  }
}

bool Epos4Bus::SettleOutstanding(Clock::time_point until) {
  while (outstanding_) {
    const auto deadline = std::min(until, outstanding_until_);
    Msv2Frame frame;
    std::string error;
    const Wait w = ReadFrame(deadline, &frame, &error);
    if (w == Wait::kFrame) {
      // The late reply of the outstanding request; a reply of another size is not its reply.
      if (frame.data.size() != outstanding_size_) continue;
      ++late_replies_;
      outstanding_ = false;
    } else if (w == Wait::kCorrupt) {
      port_.Flush();
      rx_len_ = rx_pos_ = 0;
    } else if (w == Wait::kLink || Clock::now() >= outstanding_until_) {
      ++lost_replies_;
      outstanding_ = false;
      decoder_.Reset();
      rx_len_ = rx_pos_ = 0;
      port_.Flush();
    } else {
      return false;  // `until` came first: still outstanding
    }
  }
  return true;
}

bool Epos4Bus::Transact(uint8_t opcode, const std::vector<uint8_t>& data, Msv2Frame* reply,
                        std::string* error) {
  ++transactions_;
  failure_ = Failure::kNone;
  if (outstanding_ && !urgent_) SettleOutstanding(outstanding_until_);
  const std::vector<uint8_t> frame = Msv2Encode(opcode, data);
  if (!port_.Write(frame.data(), frame.size(), error, 50)) {
    failure_ = Failure::kLink;
    return false;
  }
  const auto sent = Clock::now();
  const size_t expected = opcode == kMsv2ReadObject ? 8 : 4;
  const auto deadline =
      std::min(wait_limit_, sent + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(timeout_s_)));
  while (true) {
    const Wait w = ReadFrame(deadline, reply, error);
    if (w == Wait::kFrame) {
      // One request, one reply; a reply of the wrong size is the late answer to an earlier
      // request that was sent urgently (quick stop) and is discarded.
      if (reply->data.size() != expected && reply->opcode == kMsv2Response) {
        ++late_replies_;
        continue;
      }
      return true;
    }
    if (w == Wait::kLink) {
      failure_ = Failure::kLink;
      return false;
    }
    if (w == Wait::kCorrupt) {
      failure_ = Failure::kMalformed;
      port_.Flush();
      decoder_.Reset();
      rx_len_ = rx_pos_ = 0;
      return false;
    }
    failure_ = Failure::kTimeout;
    const double waited = std::chrono::duration<double>(Clock::now() - sent).count();
    *error = waited + 1e-3 < timeout_s_
                 ? "no reply within the freshness budget (" +
                       std::to_string(static_cast<int>(waited * 1000)) + " ms)"
                 : "no reply within " + std::to_string(static_cast<int>(timeout_s_ * 1000)) + " ms";
    // Still on its way, perhaps: no other request before it came or the late window passed.
    outstanding_ = true;
    outstanding_size_ = expected;
    outstanding_until_ = sent + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(late_window()));
    return false;
  }
}

bool Epos4Bus::Read(uint8_t node, uint16_t index, uint8_t sub, uint32_t* value,
                    std::string* error) {
  Msv2Frame reply;
  std::string why;
  uint32_t abort_code = 0;
  bool sent = Transact(kMsv2ReadObject, Msv2ReadObjectData(node, index, sub), &reply, &why);
  for (int i = 0; !sent && failure_ == Failure::kTimeout && i < retries_; ++i) {
    sent = Transact(kMsv2ReadObject, Msv2ReadObjectData(node, index, sub), &reply, &why);
  }
  if (!sent || !Msv2ParseReadReply(reply, &abort_code, value, &why)) {
    if (failure_ == Failure::kNone) failure_ = Failure::kMalformed;
    *error = Name(node, index) + ": read: " + why;
    return false;
  }
  if (abort_code != 0) {
    failure_ = Failure::kAbort;
    *error = Name(node, index) + ": read refused with abort code " + Hex(abort_code, 8);
    return false;
  }
  return true;
}

bool Epos4Bus::Write(uint8_t node, uint16_t index, uint8_t sub, uint32_t value,
                     std::string* error) {
  Msv2Frame reply;
  std::string why;
  uint32_t abort_code = 0;
  bool sent =
      Transact(kMsv2WriteObject, Msv2WriteObjectData(node, index, sub, value), &reply, &why);
  for (int i = 0; !sent && failure_ == Failure::kTimeout && i < retries_; ++i) {
    sent = Transact(kMsv2WriteObject, Msv2WriteObjectData(node, index, sub, value), &reply, &why);
  }
  if (!sent || !Msv2ParseWriteReply(reply, &abort_code, &why)) {
    if (failure_ == Failure::kNone) failure_ = Failure::kMalformed;
    *error = Name(node, index) + ": write " + Hex(value, 8) + ": " + why;
    return false;
  }
  if (abort_code != 0) {
    failure_ = Failure::kAbort;
    *error = Name(node, index) + ": write " + Hex(value, 8) + " refused with abort code " +
             Hex(abort_code, 8);
    return false;
  }
  return true;
}

bool Epos4Bus::Statusword(uint8_t node, uint16_t* sw, std::string* error) {
  uint32_t v = 0;
  if (!Read(node, kStatusword, 0, &v, error)) return false;
  *sw = static_cast<uint16_t>(v);
  return true;
}

bool Epos4Bus::FaultReset(uint8_t node, std::string* error) {
  return Write(node, kControlword, 0, 0x00, error) && Write(node, kControlword, 0, 0x80, error);
}

bool Epos4Bus::QuickStop(uint8_t node, std::string* error, double reply_wait_s) {
  const double timeout = timeout_s_;
  if (reply_wait_s > 0) timeout_s_ = std::min(timeout_s_, reply_wait_s);
  const bool ok = Write(node, kControlword, 0, 0x02, error);
  timeout_s_ = timeout;
  return ok;
}

void Epos4Bus::DiscardLateReplies(double seconds) {
  auto until = Clock::now() +
               std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  if (outstanding_) until = std::max(until, outstanding_until_);
  uint8_t buf[256];
  std::string error;
  for (double left = std::chrono::duration<double>(until - Clock::now()).count(); left > 0;
       left = std::chrono::duration<double>(until - Clock::now()).count()) {
    if (port_.Read(buf, sizeof buf, std::max(1, static_cast<int>(left * 1000)), &error) < 0) break;
  }
  outstanding_ = false;
  decoder_.Reset();
  rx_len_ = rx_pos_ = 0;
  port_.Flush();
}

bool Epos4Bus::WindowAroundPosition(uint8_t node, std::string* error) {
  if (window_counts_ <= 0) return true;
  uint32_t raw = 0;
  if (!Read(node, kPositionActual, 0, &raw, error)) return false;
  const int64_t at = static_cast<int32_t>(raw);
  const auto clamp32 = [](int64_t v) {
    return static_cast<uint32_t>(
        static_cast<int32_t>(std::clamp<int64_t>(v, INT32_MIN + 1, INT32_MAX - 1)));
  };
  return Write(node, kSoftwarePositionLimit, kMinPositionLimit, clamp32(at - window_counts_),
               error) &&
         Write(node, kSoftwarePositionLimit, kMaxPositionLimit, clamp32(at + window_counts_),
               error);
}

bool Epos4Bus::EnableVelocityMode(uint8_t node, uint32_t max_rpm, uint32_t accel_rpm_s,
                                  std::string* error) {
  uint16_t sw = 0;
  if (!Statusword(node, &sw, error)) return false;
  if (StatusFault(sw) && !FaultReset(node, error)) return false;
  // Quick stop or enabled: step back to "switched on" before changing the mode.
  if (StatusEnabled(sw) || StatusQuickStop(sw)) {
    if (!Write(node, kTargetVelocity, 0, 0, error) || !Write(node, kControlword, 0, 0x06, error)) {
      return false;
    }
  }
  const bool ok =
      Write(node, kModesOfOperation, 0, static_cast<uint8_t>(kProfileVelocityMode), error) &&
      Write(node, kMaxProfileVelocity, 0, max_rpm, error) &&
      Write(node, kProfileAcceleration, 0, accel_rpm_s, error) &&
      Write(node, kProfileDeceleration, 0, accel_rpm_s, error) &&
      Write(node, kQuickStopDeceleration, 0, 4 * accel_rpm_s, error) &&
      Write(node, kAbortConnectionOption, 0, 3, error) &&  // quick stop on host loss
      WindowAroundPosition(node, error) && Write(node, kTargetVelocity, 0, 0, error) &&
      Write(node, kControlword, 0, 0x06, error) && Write(node, kControlword, 0, 0x07, error) &&
      Write(node, kControlword, 0, 0x0F, error) && Statusword(node, &sw, error);
  if (!ok) return false;
  if (!StatusEnabled(sw)) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%04X", sw);
    *error = "EPOS4 node " + std::to_string(node) + ": not enabled after 0x06/0x07/0x0F, " +
             "statusword 0x" + buf;
    return false;
  }
  return true;
}

}  // namespace tendril::devices
