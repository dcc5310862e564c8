// MAXON SERIAL V2 host side (EPOS4 over RS232/USB, docs/DEVICES.md, maxon EPOS4): frame encoding
// with byte stuffing and CRC-CCITT, a decoder for the reply stream, and the object-dictionary
// read/write requests. Pure code, no I/O; the emulator has its own independent implementation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tendril::devices {

inline constexpr uint8_t kMsv2Dle = 0x90;
inline constexpr uint8_t kMsv2Stx = 0x02;
inline constexpr uint8_t kMsv2ReadObject = 0x60;
inline constexpr uint8_t kMsv2WriteObject = 0x68;
inline constexpr uint8_t kMsv2Response = 0x00;
inline constexpr int kMsv2MaxWords = 64;

struct Msv2Frame {
  uint8_t opcode = 0;
  std::vector<uint8_t> data;  // 2 * len bytes
};

// DLE STX opcode len data crc(LSB, MSB) with every DLE after the start doubled. `data` must have
// an even size of at most 2 * kMsv2MaxWords bytes.
std::vector<uint8_t> Msv2Encode(uint8_t opcode, const std::vector<uint8_t>& data);

// Request bodies.
std::vector<uint8_t> Msv2ReadObjectData(uint8_t node, uint16_t index, uint8_t subindex);
std::vector<uint8_t> Msv2WriteObjectData(uint8_t node, uint16_t index, uint8_t subindex,
                                         uint32_t value);

// Reply of a read (error code, value) or write (error code); false with *error if malformed.
bool Msv2ParseReadReply(const Msv2Frame& f, uint32_t* abort_code, uint32_t* value,
                        std::string* error);
bool Msv2ParseWriteReply(const Msv2Frame& f, uint32_t* abort_code, std::string* error);

// Reassembles frames from the byte stream: unstuffs, checks length and CRC, and resyncs on
// the next DLE STX after garbage or a bad frame.
class Msv2Decoder {
 public:
  enum class Result { kNone, kFrame, kCorrupt };
  // Consumes bytes until a frame is complete (kFrame, *frame filled) or broken (kCorrupt,
  // *error set). *consumed tells how many bytes were used; call again with the rest.
  Result Feed(const uint8_t* data, size_t size, size_t* consumed, Msv2Frame* frame,
              std::string* error);
  void Reset();
  uint64_t corrupt_frames() const { return corrupt_frames_; }

 private:
  enum class State { kIdle, kStart, kOpcode, kLen, kData, kCrc0, kCrc1 };
  State state_ = State::kIdle;
  bool escape_ = false;  // last byte was a DLE inside a frame
  uint8_t opcode_ = 0;
  uint8_t len_ = 0;
  std::vector<uint8_t> data_;
  uint16_t crc_ = 0;
  uint64_t corrupt_frames_ = 0;
};

}  // namespace tendril::devices
