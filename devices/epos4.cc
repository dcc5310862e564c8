#include "devices/epos4.h"

#include <algorithm>
#include <chrono>
#include <cmath>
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
  return port_.Open(path, baud, error);
}

std::string Epos4Bus::Name(uint8_t node, uint16_t index) const {
  return "EPOS4 node " + std::to_string(node) + " on " + port_.path() + ", object " + Hex(index, 4);
}

bool Epos4Bus::Transact(uint8_t opcode, const std::vector<uint8_t>& data, Msv2Frame* reply,
                        std::string* error) {
  ++transactions_;
  failure_ = Failure::kNone;
  const std::vector<uint8_t> frame = Msv2Encode(opcode, data);
  if (!port_.Write(frame.data(), frame.size(), error, 50)) {
    failure_ = Failure::kLink;
    return false;
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s_);
  uint8_t buf[256];
  while (true) {
    const auto left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) {
      failure_ = Failure::kTimeout;
      *error = "no reply within " + std::to_string(static_cast<int>(timeout_s_ * 1000)) + " ms";
      decoder_.Reset();
      port_.Flush();
      return false;
    }
    const int n = port_.Read(buf, sizeof buf, std::max(1, static_cast<int>(left * 1000)), error);
    if (n < 0) {
      failure_ = Failure::kLink;
      return false;
    }
    size_t pos = 0;
    while (pos < static_cast<size_t>(n)) {
      size_t used = 0;
      std::string why;
      const auto r = decoder_.Feed(buf + pos, static_cast<size_t>(n) - pos, &used, reply, &why);
      pos += used;
      if (r == Msv2Decoder::Result::kCorrupt) {
        failure_ = Failure::kMalformed;
        *error = "corrupt reply: " + why;
        port_.Flush();
        return false;
      }
      if (r == Msv2Decoder::Result::kFrame) return true;  // one request, one reply
    }
  }
}

bool Epos4Bus::Read(uint8_t node, uint16_t index, uint8_t sub, uint32_t* value,
                    std::string* error) {
  Msv2Frame reply;
  std::string why;
  uint32_t abort_code = 0;
  if (!Transact(kMsv2ReadObject, Msv2ReadObjectData(node, index, sub), &reply, &why) ||
      !Msv2ParseReadReply(reply, &abort_code, value, &why)) {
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
  if (!Transact(kMsv2WriteObject, Msv2WriteObjectData(node, index, sub, value), &reply, &why) ||
      !Msv2ParseWriteReply(reply, &abort_code, &why)) {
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
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  uint8_t buf[256];
  std::string error;
  for (double left = seconds; left > 0;
       left = std::chrono::duration<double>(until - Clock::now()).count()) {
    if (port_.Read(buf, sizeof buf, std::max(1, static_cast<int>(left * 1000)), &error) < 0) break;
  }
  decoder_.Reset();
  port_.Flush();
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
      Write(node, kTargetVelocity, 0, 0, error) && Write(node, kControlword, 0, 0x06, error) &&
      Write(node, kControlword, 0, 0x07, error) && Write(node, kControlword, 0, 0x0F, error) &&
      Statusword(node, &sw, error);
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
