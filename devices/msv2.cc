#include "devices/msv2.h"

#include <cstdio>

#include "devices/crc.h"

namespace tendril::devices {
namespace {

void PushStuffed(std::vector<uint8_t>* out, uint8_t b) {
  out->push_back(b);
  if (b == kMsv2Dle) out->push_back(b);
}

std::string Hex(uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

uint32_t U32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

}  // namespace

std::vector<uint8_t> Msv2Encode(uint8_t opcode, const std::vector<uint8_t>& data) {
  const uint8_t len = static_cast<uint8_t>(data.size() / 2);
  const uint16_t crc = Msv2Crc(opcode, len, data.data());
  std::vector<uint8_t> out = {kMsv2Dle, kMsv2Stx};
  PushStuffed(&out, opcode);
  PushStuffed(&out, len);
  for (size_t i = 0; i < 2u * len; ++i) PushStuffed(&out, data[i]);
  PushStuffed(&out, static_cast<uint8_t>(crc & 0xFF));
  PushStuffed(&out, static_cast<uint8_t>(crc >> 8));
  return out;
}

std::vector<uint8_t> Msv2ReadObjectData(uint8_t node, uint16_t index, uint8_t subindex) {
  return {node, static_cast<uint8_t>(index & 0xFF), static_cast<uint8_t>(index >> 8), subindex};
}

std::vector<uint8_t> Msv2WriteObjectData(uint8_t node, uint16_t index, uint8_t subindex,
                                         uint32_t value) {
  return {node,
          static_cast<uint8_t>(index & 0xFF),
          static_cast<uint8_t>(index >> 8),
          subindex,
          static_cast<uint8_t>(value),
          static_cast<uint8_t>(value >> 8),
          static_cast<uint8_t>(value >> 16),
          static_cast<uint8_t>(value >> 24)};
}

bool Msv2ParseReadReply(const Msv2Frame& f, uint32_t* abort_code, uint32_t* value,
                        std::string* error) {
  if (f.opcode != kMsv2Response || f.data.size() != 8) {
    *error = "read-object reply with opcode " + Hex(f.opcode, 2) + " and " +
             std::to_string(f.data.size()) + " data bytes (expected 0x00 and 8)";
    return false;
  }
  *abort_code = U32(f.data.data());
  *value = U32(f.data.data() + 4);
  return true;
}

bool Msv2ParseWriteReply(const Msv2Frame& f, uint32_t* abort_code, std::string* error) {
  if (f.opcode != kMsv2Response || f.data.size() != 4) {
    *error = "write-object reply with opcode " + Hex(f.opcode, 2) + " and " +
             std::to_string(f.data.size()) + " data bytes (expected 0x00 and 4)";
    return false;
  }
  *abort_code = U32(f.data.data());
  return true;
}

void Msv2Decoder::Reset() {
  state_ = State::kIdle;
  escape_ = false;
  data_.clear();
}

Msv2Decoder::Result Msv2Decoder::Feed(const uint8_t* data, size_t size, size_t* consumed,
                                      Msv2Frame* frame, std::string* error) {
  for (size_t i = 0; i < size; ++i) {
    uint8_t b = data[i];
    if (state_ == State::kIdle) {
      if (b == kMsv2Dle) state_ = State::kStart;
      continue;
    }
    if (state_ == State::kStart) {
      state_ = b == kMsv2Stx ? State::kOpcode : (b == kMsv2Dle ? State::kStart : State::kIdle);
      escape_ = false;
      continue;
    }
    // Inside a frame: DLE DLE is one data byte, DLE STX restarts a frame.
    if (escape_) {
      escape_ = false;
      if (b == kMsv2Stx) {
        ++corrupt_frames_;
        *error = "frame restarted by DLE STX before its end";
        state_ = State::kOpcode;
        *consumed = i + 1;
        return Result::kCorrupt;
      }
      if (b != kMsv2Dle) {
        ++corrupt_frames_;
        *error = "unstuffed DLE followed by " + Hex(b, 2);
        Reset();
        *consumed = i + 1;
        return Result::kCorrupt;
      }
    } else if (b == kMsv2Dle) {
      escape_ = true;
      continue;
    }
    switch (state_) {
      case State::kOpcode:
        opcode_ = b;
        state_ = State::kLen;
        break;
      case State::kLen:
        len_ = b;
        if (len_ > kMsv2MaxWords) {
          ++corrupt_frames_;
          *error = "frame length " + std::to_string(len_) + " words exceeds " +
                   std::to_string(kMsv2MaxWords);
          Reset();
          *consumed = i + 1;
          return Result::kCorrupt;
        }
        data_.clear();
        state_ = len_ == 0 ? State::kCrc0 : State::kData;
        break;
      case State::kData:
        data_.push_back(b);
        if (data_.size() == 2u * len_) state_ = State::kCrc0;
        break;
      case State::kCrc0:
        crc_ = b;
        state_ = State::kCrc1;
        break;
      case State::kCrc1: {
        crc_ = static_cast<uint16_t>(crc_ | b << 8);
        const uint16_t expected = Msv2Crc(opcode_, len_, data_.data());
        *consumed = i + 1;
        if (expected != crc_) {
          ++corrupt_frames_;
          *error = "frame CRC " + Hex(crc_, 4) + " != computed " + Hex(expected, 4) + " (opcode " +
                   Hex(opcode_, 2) + ", " + std::to_string(len_) + " words)";
          Reset();
          return Result::kCorrupt;
        }
        frame->opcode = opcode_;
        frame->data = data_;
        Reset();
        return Result::kFrame;
      }
      default:
        break;
    }
  }
  *consumed = size;
  return Result::kNone;
}

}  // namespace tendril::devices
