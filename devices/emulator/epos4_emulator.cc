#include "devices/emulator/epos4_emulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "devices/realtime.h"

namespace tendril::emulator {
namespace {

constexpr uint8_t kDle = 0x90, kStx = 0x02;
constexpr uint32_t kNoObject = 0x06020000;  // object does not exist
constexpr uint32_t kReadOnly = 0x06010002;  // attempt to write a read-only object
constexpr uint32_t kBadValue = 0x06090030;  // value range exceeded
constexpr uint32_t kBadState = 0x08000022;  // not possible in the present device state

// CRC-CCITT as CRC-16/XMODEM over the bytes in transmission order of maxon's words: len,
// opcode, then each data word high byte first. Equivalent to maxon's augmented word algorithm
// that the host client implements; the two check each other.
uint16_t Crc(uint8_t opcode, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> seq = {static_cast<uint8_t>(data.size() / 2), opcode};
  for (size_t i = 0; i + 1 < data.size(); i += 2) {
    seq.push_back(data[i + 1]);
    seq.push_back(data[i]);
  }
  uint16_t crc = 0;
  for (uint8_t b : seq) {
    crc ^= static_cast<uint16_t>(b << 8);
    for (int k = 0; k < 8; ++k) {
      crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

uint32_t Le32(const uint8_t* p) {
  return p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24;
}

}  // namespace

Epos4Emulator::Epos4Emulator(PhysicalArm* arm, Epos4Options options)
    : arm_(arm), options_(options), rng_(options.seed) {
  for (int i = 0; i < 3; ++i) drives_[i].node = static_cast<uint8_t>(options_.node_ids[i]);
  for (auto& f : inject_) f = 0;
  for (auto& r : applied_rpm_) r = 0;
  for (auto& e : error_code_) e = 0;
}

Vec3 Epos4Emulator::tendons_at_last_request() const {
  std::lock_guard<std::mutex> lock(heard_mu_);
  return heard_tendons_;
}

void Epos4Emulator::CheckLimits(int i, double counts, double rpm) {
  Drive& d = drives_[i];
  // maxon's firmware checks the position actual against 0x607D in every mode; outside it the
  // drive sets error 0x8A82 (software position limit error) and its fault reaction quick-stops
  // on 0x6085 before it goes to fault (docs/DEVICES.md, Decisions: the position-limit window).
  if (d.state == State::kEnabled && (counts < d.min_limit || counts > d.max_limit)) {
    d.state = State::kFaultReaction;
    d.error_code = 0x8A82;
    UpdateMotor(i);
  } else if (d.state == State::kFaultReaction && std::abs(rpm) < 1.0) {
    d.state = State::kFault;
    UpdateMotor(i);
  }
  error_code_[i] = d.error_code;
}

Epos4Emulator::~Epos4Emulator() { Stop(); }

bool Epos4Emulator::Start(std::string* error) {
  if (!pty_.Open(error)) return false;
  running_ = true;
  thread_ = std::thread([this] { Run(); });
  return true;
}

void Epos4Emulator::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  pty_.Close();
}

double Epos4Emulator::ByteTime() const {
  int baud = options_.baud > 0 ? options_.baud : pty_.ClientBaud();
  if (baud <= 0) baud = 115200;
  return 10.0 / baud;  // start bit, 8 data bits, stop bit
}

void Epos4Emulator::SendDueReplies(double now) {
  while (!replies_.empty() && replies_.front().due_s <= now) {
    pty_.Write(replies_.front().bytes.data(), replies_.front().bytes.size());
    replies_.pop_front();
  }
}

void Epos4Emulator::Run() {
  // A device answers on its own hardware whatever the host's load: the emulator runs above
  // normal threads but below the planner and the links, never at a real-time priority inherited
  // from the thread that created it, so what the links measure is the host's own scheduling
  // (docs/DEVICES.md, Decisions: Threads).
  devices::UseDeviceScheduling();
  uint8_t buf[512];
  while (running_) {
    // Wait for requests, but not past the time the next reply is due.
    int wait_ms = 2;
    if (!replies_.empty()) {
      const double left = replies_.front().due_s - arm_->Now();
      if (left < 0.001) {
        if (left > 0) std::this_thread::sleep_for(std::chrono::duration<double>(left));
        SendDueReplies(arm_->Now());
        continue;
      }
      wait_ms = std::min(2, static_cast<int>(left * 1000));
    }
    const int n = pty_.Read(buf, sizeof buf, wait_ms);
    const double now = arm_->Now();
    const ArmTruth truth = arm_->Sample();
    for (int i = 0; i < 3; ++i) {
      Drive& d = drives_[i];
      CheckLimits(i, truth.counts[i], truth.velocity_rpm[i]);
      const uint16_t code = inject_[i].exchange(0);
      if (code != 0) {
        d.state = State::kFault;
        d.error_code = code;
        error_code_[i] = code;
        UpdateMotor(i);
      }
      // Host gone: the drive reacts as its abort connection option (0x6007) says.
      if (d.abort_option != 0 && d.state == State::kEnabled &&
          now - d.last_request_s > options_.link_watchdog_s) {
        d.state = State::kFault;
        d.error_code = 0x8130;
        UpdateMotor(i);
      }
    }
    if (line_silent_) {
      // A dead line: what the host sends is not heard, what was on its way is lost.
      replies_.clear();
      in_frame_ = dle_ = false;
      continue;
    }
    if (n > 0) Receive(buf, static_cast<size_t>(n), now);
    SendDueReplies(arm_->Now());
  }
}

void Epos4Emulator::Receive(const uint8_t* buf, size_t n, double now) {
  for (size_t k = 0; k < n; ++k) {
    const uint8_t b = buf[k];
    ++frame_bytes_;
    // Unstuffing: DLE DLE is data, DLE STX starts a frame, anything else after DLE is noise.
    if (dle_) {
      dle_ = false;
      if (b == kStx) {
        in_frame_ = true;
        raw_.clear();
        frame_bytes_ = 2;
        continue;
      }
      if (b != kDle) {
        in_frame_ = false;
        continue;
      }
    } else if (b == kDle) {
      dle_ = true;
      continue;
    }
    if (!in_frame_) continue;
    raw_.push_back(b);
    if (raw_.size() >= 2 && raw_.size() == 2u + 2u * raw_[1] + 2u) {
      in_frame_ = false;
      const uint8_t opcode = raw_[0];
      const std::vector<uint8_t> data(raw_.begin() + 2, raw_.end() - 2);
      const uint16_t crc = static_cast<uint16_t>(raw_[raw_.size() - 2] | raw_.back() << 8);
      if (crc != Crc(opcode, data)) {
        ++bad_frames_;
        continue;  // a real EPOS4 stays silent on a CRC error
      }
      // The host wrote the frame at once; on the wire its last byte lands this much later.
      frame_done_s_ = now + static_cast<double>(frame_bytes_) * ByteTime();
      OnFrame(opcode, data);
    }
  }
}

void Epos4Emulator::OnFrame(uint8_t opcode, const std::vector<uint8_t>& data) {
  ++requests_;
  if (data.size() < 4) return;
  Drive* d = nullptr;
  int i = 0;
  for (; i < 3; ++i) {
    if (drives_[i].node == data[0]) {
      d = &drives_[i];
      break;
    }
  }
  if (d == nullptr) return;  // no such node behind the gateway: no answer
  frame_node_index_ = i;
  d->last_request_s = arm_->Now();
  {
    const Vec3 tendons = arm_->Sample().tendons;
    std::lock_guard<std::mutex> lock(heard_mu_);
    heard_tendons_ = tendons;
  }
  const uint16_t index = static_cast<uint16_t>(data[1] | data[2] << 8);
  const uint8_t sub = data[3];
  // Silent: requests still reach the drive (it acts on them) but no reply comes back.
  if (opcode == 0x60 && data.size() == 4) {
    uint32_t value = 0;
    const uint32_t abort_code = ReadObject(d, index, sub, &value);
    Respond({static_cast<uint8_t>(abort_code), static_cast<uint8_t>(abort_code >> 8),
             static_cast<uint8_t>(abort_code >> 16), static_cast<uint8_t>(abort_code >> 24),
             static_cast<uint8_t>(value), static_cast<uint8_t>(value >> 8),
             static_cast<uint8_t>(value >> 16), static_cast<uint8_t>(value >> 24)});
  } else if (opcode == 0x68 && data.size() == 8) {
    const uint32_t abort_code = WriteObject(d, index, sub, Le32(&data[4]));
    UpdateMotor(i);
    Respond({static_cast<uint8_t>(abort_code), static_cast<uint8_t>(abort_code >> 8),
             static_cast<uint8_t>(abort_code >> 16), static_cast<uint8_t>(abort_code >> 24)});
  }
}

void Epos4Emulator::Respond(const std::vector<uint8_t>& data) {
  if (silent_) return;
  const uint8_t opcode = 0x00;
  const uint16_t crc = Crc(opcode, data);
  std::vector<uint8_t> body = {opcode, static_cast<uint8_t>(data.size() / 2)};
  body.insert(body.end(), data.begin(), data.end());
  body.push_back(crc & 0xFF);
  body.push_back(crc >> 8);
  Reply reply;
  reply.bytes = {kDle, kStx};
  for (uint8_t b : body) {
    reply.bytes.push_back(b);
    if (b == kDle) reply.bytes.push_back(kDle);
  }
  // Nodes behind the first one answer through its CAN gateway; the reply then takes its bytes'
  // time on the line, after the previous one (docs/DEVICES.md, Timing).
  double start = frame_done_s_ + (frame_node_index_ == 0 ? 0.0 : options_.gateway_delay_s);
  start = std::max(start, line_free_s_);
  reply.due_s = start + static_cast<double>(reply.bytes.size()) * ByteTime();
  if (jitter_ && reply.due_s - last_delay_s_ > options_.jitter_spacing_s &&
      std::uniform_real_distribution<double>(0, 1)(rng_) < options_.jitter_probability) {
    const double delay =
        std::uniform_real_distribution<double>(options_.jitter_min_s, options_.jitter_max_s)(rng_);
    reply.due_s += delay;
    last_delay_s_ = reply.due_s;
    ++delayed_replies_;
  }
  line_free_s_ = reply.due_s;
  replies_.push_back(std::move(reply));
}

uint16_t Epos4Emulator::Statusword(const Drive& d) const {
  switch (d.state) {
    case State::kSwitchOnDisabled:
      return 0x0250;
    case State::kReadyToSwitchOn:
      return 0x0231;
    case State::kSwitchedOn:
      return 0x0233;
    case State::kEnabled:
      return 0x0237;
    case State::kQuickStop:
      return 0x0217;
    case State::kFaultReaction:
      return 0x021F;
    case State::kFault:
      return 0x0218;
  }
  return 0;
}

void Epos4Emulator::Controlword(Drive* d, uint16_t cw) {
  const bool reset_edge = (cw & 0x80) && !(d->controlword & 0x80);
  d->controlword = cw;
  if (d->state == State::kFaultReaction) return;  // runs to kFault by itself
  if (d->state == State::kFault) {
    if (reset_edge) {
      d->state = State::kSwitchOnDisabled;
      d->error_code = 0;
    }
    return;
  }
  if ((cw & 0x02) == 0) {  // disable voltage
    d->state = State::kSwitchOnDisabled;
  } else if ((cw & 0x06) == 0x02) {  // quick stop
    d->state = d->state == State::kEnabled ? State::kQuickStop : State::kSwitchOnDisabled;
  } else if ((cw & 0x0F) == 0x06) {  // shutdown
    if (d->state != State::kQuickStop) d->state = State::kReadyToSwitchOn;
  } else if ((cw & 0x0F) == 0x07) {  // switch on / disable operation
    if (d->state == State::kReadyToSwitchOn || d->state == State::kEnabled) {
      d->state = State::kSwitchedOn;
    }
  } else if ((cw & 0x0F) == 0x0F) {  // enable operation
    if (d->state == State::kReadyToSwitchOn || d->state == State::kSwitchedOn ||
        d->state == State::kQuickStop) {
      d->state = State::kEnabled;
    }
  }
}

uint32_t Epos4Emulator::ReadObject(Drive* d, uint16_t index, uint8_t sub, uint32_t* value) {
  const int i = static_cast<int>(d - drives_.data());
  if (index == 0x607D) {
    if (sub > 2) return kNoObject;
    *value = sub == 0   ? 2u
             : sub == 1 ? static_cast<uint32_t>(d->min_limit)
                        : static_cast<uint32_t>(d->max_limit);
    return 0;
  }
  if (sub != 0 && index != 0x1018) return kNoObject;
  switch (index) {
    case 0x1000:
      *value = 0x00020192;
      return 0;  // CiA 402 servo drive
    case 0x1001:
      *value = d->state == State::kFault ? 0x01 : 0x00;
      return 0;
    case 0x603F:
      *value = d->error_code;
      return 0;
    case 0x6040:
      *value = d->controlword;
      return 0;
    case 0x6041:
      *value = Statusword(*d);
      return 0;
    case 0x6060:
      *value = static_cast<uint8_t>(d->mode);
      return 0;
    case 0x6061:
      *value = static_cast<uint8_t>(d->mode);
      return 0;
    case 0x60FF:
      *value = static_cast<uint32_t>(d->target_rpm);
      return 0;
    case 0x607F:
      *value = d->max_rpm;
      return 0;
    case 0x6083:
      *value = d->accel;
      return 0;
    case 0x6084:
      *value = d->decel;
      return 0;
    case 0x6085:
      *value = d->quick_stop_decel;
      return 0;
    case 0x6007:
      *value = d->abort_option;
      return 0;
    case 0x6064: {
      const ArmTruth t = arm_->Sample();
      *value = static_cast<uint32_t>(static_cast<int32_t>(std::lround(t.counts[i])));
      return 0;
    }
    case 0x606C: {
      const ArmTruth t = arm_->Sample();
      *value = static_cast<uint32_t>(static_cast<int32_t>(std::lround(t.velocity_rpm[i])));
      return 0;
    }
    default:
      return kNoObject;
  }
}

uint32_t Epos4Emulator::WriteObject(Drive* d, uint16_t index, uint8_t sub, uint32_t value) {
  if (index == 0x607D) {
    if (sub == 0) return kReadOnly;
    if (sub > 2) return kNoObject;
    (sub == 1 ? d->min_limit : d->max_limit) = static_cast<int32_t>(value);
    return 0;
  }
  if (sub != 0) return kNoObject;
  switch (index) {
    case 0x6040:
      Controlword(d, static_cast<uint16_t>(value));
      return 0;
    case 0x6060:
      if (d->state == State::kEnabled) return kBadState;
      d->mode = static_cast<int8_t>(value);
      return 0;
    case 0x60FF:
      d->target_rpm = static_cast<int32_t>(value);
      return 0;
    case 0x607F:
      if (value == 0 || value > 50000) return kBadValue;
      d->max_rpm = value;
      return 0;
    case 0x6083:
      d->accel = value;
      return 0;
    case 0x6084:
      d->decel = value;
      return 0;
    case 0x6085:
      d->quick_stop_decel = value;
      return 0;
    case 0x6007:
      d->abort_option = static_cast<uint16_t>(value);
      return 0;
    case 0x1000:
    case 0x1001:
    case 0x603F:
    case 0x6041:
    case 0x6061:
    case 0x6064:
    case 0x606C:
      return kReadOnly;
    default:
      return kNoObject;
  }
}

void Epos4Emulator::UpdateMotor(int i) {
  const Drive& d = drives_[i];
  double rpm = 0;
  if (d.state == State::kEnabled && d.mode == 3) {
    rpm = std::clamp<double>(d.target_rpm, -static_cast<double>(d.max_rpm),
                             static_cast<double>(d.max_rpm));
  }
  // Profile velocity mode ramps to a new target at the profile acceleration (0x6083) or, when
  // slowing down, the profile deceleration (0x6084); a quick stop at its own deceleration
  // (0x6085); a drive in fault or disabled stops at once (docs/DEVICES.md, Timing).
  double ramp = 0;
  if (d.state == State::kEnabled) {
    const double from = applied_rpm_[i];
    const bool slower = std::abs(rpm) < std::abs(from) || rpm * from < 0;
    ramp = slower ? d.decel : d.accel;
  } else if (d.state == State::kQuickStop || d.state == State::kFaultReaction) {
    ramp = d.quick_stop_decel;
  }
  applied_rpm_[i] = rpm;
  arm_->SetMotorSetpoint(i, rpm, ramp);
}

}  // namespace tendril::emulator
