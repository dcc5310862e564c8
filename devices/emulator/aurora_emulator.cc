#include "devices/emulator/aurora_emulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "devices/realtime.h"

namespace tendril::emulator {
namespace {

// CRC-16 of the Combined API, bit by bit (the host client uses a table; each checks the other).
uint16_t Crc(const uint8_t* p, size_t n) {
  uint16_t crc = 0;
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0xA001 : crc >> 1;
  }
  return crc;
}
uint16_t Crc(const std::string& s) {
  return Crc(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

std::string Hex(uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%0*X", digits, v);
  return buf;
}

// "+01234" style field: sign and `digits` decimal digits of round(v * scale).
std::string Signed(double v, double scale, int digits) {
  long n = std::lround(v * scale);
  const long cap = static_cast<long>(std::pow(10, digits)) - 1;
  if (n > cap) n = cap;
  if (n < -cap) n = -cap;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%c%0*ld", n < 0 ? '-' : '+', digits, n < 0 ? -n : n);
  return buf;
}

void PutU16(std::vector<uint8_t>* b, uint16_t v) {
  b->push_back(v & 0xFF);
  b->push_back(v >> 8);
}
void PutU32(std::vector<uint8_t>* b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back((v >> (8 * i)) & 0xFF);
}
void PutF32(std::vector<uint8_t>* b, double v) {
  const float f = static_cast<float>(v);
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  PutU32(b, bits);
}

int BaudFromCode(char c) {
  switch (c) {
    case '0':
      return 9600;
    case '2':
      return 19200;
    case '3':
      return 38400;
    case '4':
      return 57600;
    case '5':
      return 115200;
    case '6':
      return 921600;
    case 'A':
      return 230400;
    default:
      return 0;  // 14400 and 1228739 have no termios rate here
  }
}

// Quaternion (w, x, y, z) of the shortest rotation taking +z to `axis`: a 5-DOF coil has no
// roll, so this is the convention the device reports.
void AxisQuaternion(const Vec3& axis, double q[4]) {
  const Eigen::Quaterniond r = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis);
  q[0] = r.w();
  q[1] = r.x();
  q[2] = r.y();
  q[3] = r.z();
}

constexpr uint32_t kPortOk = 0x31;  // occupied, initialized, enabled

}  // namespace

AuroraEmulator::AuroraEmulator(PhysicalArm* arm, AuroraOptions options)
    : arm_(arm), options_(options), rng_(options.seed), jitter_rng_(options.seed + 1) {}

AuroraEmulator::~AuroraEmulator() { Stop(); }

bool AuroraEmulator::Start(std::string* error) {
  if (!pty_.Open(error)) return false;
  running_ = true;
  thread_ = std::thread([this] { Run(); });
  return true;
}

void AuroraEmulator::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  pty_.Close();
}

void AuroraEmulator::Run() {
  // A device answers on its own hardware whatever the host's load: the emulator runs above
  // normal threads but below the planner and the links, never at a real-time priority inherited
  // from the thread that created it, so what the links measure is the host's own scheduling
  // (docs/DEVICES.md, Decisions: Threads).
  devices::UseDeviceScheduling();
  uint8_t buf[512];
  bool was_unplugged = false;
  while (running_) {
    const int n = pty_.Read(buf, sizeof buf, 2);
    const double now = arm_->Now();
    MeasureIfDue(now);
    if (unplugged_) {
      // Cable out: nothing is heard; on replug the device has rebooted at 9600 baud.
      was_unplugged = true;
      continue;
    }
    if (was_unplugged) {
      was_unplugged = false;
      initialized_ = tracking_ = false;
      handles_.clear();
      baud_ = 9600;
      line_.clear();
    }
    if (reset_at_s_ >= 0 && now >= reset_at_s_) {
      // The reaction to the host's serial break, which a pty cannot carry (docs/docs/DEVICES.md):
      // the device reboots at 9600 baud and announces it.
      reset_at_s_ = -1;
      baud_ = 9600;
      initialized_ = tracking_ = false;
      Reply("RESET");
    }
    if (n <= 0) continue;
    // Bytes sent at another rate than the device's arrive as garbage: drop them.
    if (pty_.ClientBaud() != baud_) {
      line_.clear();
      continue;
    }
    for (int i = 0; i < n; ++i) {
      const char c = static_cast<char>(buf[i]);
      if (c == '\r') {
        HandleLine(line_);
        line_.clear();
      } else if (line_.size() < 256) {
        line_ += c;
      }
    }
  }
}

void AuroraEmulator::MeasureIfDue(double now) {
  if (now >= next_frame_s_) {
    Measure(now);
    const double period = 1.0 / options_.frame_rate_hz;
    next_frame_s_ = std::max(next_frame_s_ + period, now);
  }
  while (!pipeline_.empty() && pipeline_.front().valid_after_s <= now) {
    current_ = pipeline_.front();
    pipeline_.erase(pipeline_.begin());
  }
}

void AuroraEmulator::Measure(double now) {
  if (stale_) return;  // frozen: the same frame is reported again and again
  const ArmTruth truth = arm_->Sample();
  const Iso3 to_tracker = arm_->model().tracker.tracker_to_base.inverse();
  std::normal_distribution<double> noise(0.0, options_.noise_mm);
  Measurement m;
  m.frame = ++frame_counter_;
  m.valid_after_s = now + options_.latency_s;
  const Vec3 tip = to_tracker * truth.tip * 1000.0;
  const Vec3 obs = to_tracker * truth.obstacle * 1000.0;
  for (int k = 0; k < 3; ++k) {
    m.tip_mm[k] = tip[k] + noise(rng_);
    m.obstacle_mm[k] = obs[k] + noise(rng_);
  }
  AxisQuaternion(to_tracker.linear() * truth.tip_axis, m.tip_q);
  pipeline_.push_back(m);
}

void AuroraEmulator::Reply(const std::string& body) {
  const std::string out = body + Hex(Crc(body), 4) + "\r";
  Send(reinterpret_cast<const uint8_t*>(out.data()), out.size());
}

void AuroraEmulator::Send(const uint8_t* data, size_t size) {
  double delay = options_.paced ? static_cast<double>(size) * 10.0 / std::max(1, baud_.load()) : 0;
  const double now = arm_->Now();
  if (jitter_ && now - last_delay_s_ > 0.1 &&
      std::uniform_real_distribution<double>(0, 1)(jitter_rng_) < options_.jitter_probability) {
    delay += std::uniform_real_distribution<double>(0.020, 0.040)(jitter_rng_);
    last_delay_s_ = now;
  }
  // The device keeps measuring while its reply is on the way.
  for (const double until = now + delay; arm_->Now() < until;) {
    std::this_thread::sleep_for(
        std::chrono::duration<double>(std::min(0.001, until - arm_->Now())));
    MeasureIfDue(arm_->Now());
  }
  pty_.Write(data, size);
}

void AuroraEmulator::HandleLine(const std::string& line) {
  ++commands_;
  std::string name, params;
  const size_t colon = line.find(':');
  if (colon != std::string::npos) {
    // "CMD:params" + 4 hex CRC over everything before it.
    if (line.size() < colon + 5) {
      Reply("ERROR03");
      return;
    }
    const std::string crc_text = line.substr(line.size() - 4);
    const std::string covered = line.substr(0, line.size() - 4);
    if (crc_text != Hex(Crc(covered), 4)) {
      Reply("ERROR04");
      return;
    }
    name = line.substr(0, colon);
    params = covered.substr(colon + 1);
  } else {
    const size_t space = line.find(' ');
    name = line.substr(0, space);
    params = space == std::string::npos ? "" : line.substr(space + 1);
  }
  const std::string reply = Execute(name, params);
  if (!reply.empty()) Reply(reply);
}

std::string AuroraEmulator::Execute(const std::string& name, const std::string& params) {
  if (name == "INIT") {
    if (options_.ignore_first_init && !init_ignored_) {
      init_ignored_ = true;
      reset_at_s_ = arm_->Now() + 0.3;
      return "";
    }
    initialized_ = true;
    tracking_ = false;
    handles_ = {{0x0A}, {0x0B}};
    return "OKAY";
  }
  if (name == "COMM") {
    if (params.size() != 5 || BaudFromCode(params[0]) == 0 || params.substr(1) != "0000") {
      return "ERROR06";
    }
    Reply("OKAY");  // at the old rate, then switch
    baud_ = BaudFromCode(params[0]);
    return "";
  }
  if (name == "BEEP" || name == "VER") return name == "VER" ? "Aurora emulator 1.0" : "1";
  if (!initialized_) return "ERROR10";
  if (name == "PHSR") {
    const std::string mode = params.empty() ? "00" : params;
    std::string out;
    int count = 0;
    for (const Handle& h : handles_) {
      bool listed = mode == "00";
      if (mode == "02") listed = !h.initialized;
      if (mode == "03") listed = h.initialized && !h.enabled;
      if (mode == "04") listed = h.enabled;
      if (!listed) continue;
      ++count;
      out += Hex(h.id, 2) + (h.enabled ? "031" : h.initialized ? "011" : "001");
    }
    return Hex(count, 2) + out;
  }
  if (name == "PINIT" || name == "PENA" || name == "PDIS") {
    if (params.size() < 2) return "ERROR07";
    for (Handle& h : handles_) {
      if (Hex(h.id, 2) != params.substr(0, 2)) continue;
      if (name == "PINIT") h.initialized = true;
      if (name == "PENA") {
        if (!h.initialized) return "ERROR0E";
        h.enabled = true;
      }
      if (name == "PDIS") h.enabled = false;
      return "OKAY";
    }
    return "ERROR08";
  }
  if (name == "TSTART") {
    bool any = false;
    for (const Handle& h : handles_) any = any || h.enabled;
    if (!any) return "ERROR12";
    if (params == "80") frame_counter_ = 0;
    tracking_ = true;
    return "OKAY";
  }
  if (name == "TSTOP") {
    tracking_ = false;
    return "OKAY";
  }
  if (name == "BX" || name == "TX") {
    if (!tracking_) return "ERROR0C";
    if (error_reply_) {
      tracking_ = false;  // the device dropped out of tracking mode
      return "ERROR0C";
    }
    ++frames_served_;
    if (name == "TX") return BuildTx(current_);
    const std::vector<uint8_t> frame = BuildBx(current_);
    Send(frame.data(), frame.size());
    return "";
  }
  return "ERROR01";
}

std::vector<uint8_t> AuroraEmulator::BuildBx(const Measurement& m) const {
  std::vector<uint8_t> body;
  int enabled = 0;
  for (const Handle& h : handles_) enabled += h.enabled;
  body.push_back(static_cast<uint8_t>(enabled));
  for (size_t i = 0; i < handles_.size(); ++i) {
    const Handle& h = handles_[i];
    if (!h.enabled) continue;
    const bool obstacle = i == 1;
    const bool missing = obstacle && obstacle_missing_;
    body.push_back(h.id);
    body.push_back(missing ? 0x02 : 0x01);
    if (!missing) {
      const double* q = obstacle ? m.obstacle_q : m.tip_q;
      const double* p = obstacle ? m.obstacle_mm : m.tip_mm;
      for (int k = 0; k < 4; ++k) PutF32(&body, q[k]);
      for (int k = 0; k < 3; ++k) PutF32(&body, p[k]);
      PutF32(&body, 0.12);  // RMS error [mm]
    }
    PutU32(&body, kPortOk);
    PutU32(&body, m.frame);
  }
  PutU16(&body, 0);  // system status
  std::vector<uint8_t> out = {0xC4, 0xA5};
  PutU16(&out, static_cast<uint16_t>(body.size()));
  PutU16(&out, Crc(out.data(), 4));
  out.insert(out.end(), body.begin(), body.end());
  uint16_t body_crc = Crc(body.data(), body.size());
  if (crc_errors_) body_crc ^= 0x5A5A;
  PutU16(&out, body_crc);
  return out;
}

std::string AuroraEmulator::BuildTx(const Measurement& m) const {
  int enabled = 0;
  for (const Handle& h : handles_) enabled += h.enabled;
  std::string out = Hex(enabled, 2);
  for (size_t i = 0; i < handles_.size(); ++i) {
    const Handle& h = handles_[i];
    if (!h.enabled) continue;
    const bool obstacle = i == 1;
    out += Hex(h.id, 2);
    if (obstacle && obstacle_missing_) {
      out += "MISSING";
    } else {
      const double* q = obstacle ? m.obstacle_q : m.tip_q;
      const double* p = obstacle ? m.obstacle_mm : m.tip_mm;
      for (int k = 0; k < 4; ++k) out += Signed(q[k], 1e4, 5);
      for (int k = 0; k < 3; ++k) out += Signed(p[k], 100, 6);
      out += Signed(0.12, 1e4, 5);
    }
    out += Hex(kPortOk, 8) + Hex(m.frame, 8) + "\n";
  }
  return out + "0000";
}

}  // namespace tendril::emulator
