// NDI Combined API (Aurora) host side: command framing, reply checks, BX and TX parsing and a
// stream assembler for the bytes of a serial line (docs/DEVICES.md, NDI Combined API).
// Pure functions and one small class; no I/O. The device emulator has its own independent code.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/types.h"

namespace tendril::devices {

inline constexpr int kNdiMaxTools = 8;
inline constexpr uint8_t kNdiBxMagic0 = 0xC4;  // BX frames start with 0xA5C4, little-endian
inline constexpr uint8_t kNdiBxMagic1 = 0xA5;
inline constexpr size_t kNdiMaxBxBody = 2048;
inline constexpr size_t kNdiMaxAsciiReply = 2048;

// Port status bits.
inline constexpr uint32_t kPortOccupied = 0x01;
inline constexpr uint32_t kPortInitialized = 0x10;
inline constexpr uint32_t kPortEnabled = 0x20;
inline constexpr uint32_t kPortOutOfVolume = 0x40;
inline constexpr uint32_t kPortPartiallyOut = 0x80;
// Handle status in BX replies.
inline constexpr uint8_t kHandleValid = 0x01;
inline constexpr uint8_t kHandleMissing = 0x02;
inline constexpr uint8_t kHandleDisabled = 0x04;

// "INIT:" -> "INIT:E3A5\r": the command with its CRC-16/ARC as 4 uppercase hex digits and CR.
std::string NdiFrameCommand(std::string_view command);
// 4 uppercase hex digits of v.
std::string Hex4(uint16_t v);

// Checks a reply line (without its CR): body + 4 hex CRC. On success *body is the line without
// the CRC. Errors quote what was received.
bool NdiCheckReply(std::string_view line, std::string* body, std::string* error);
// "ERROR0D" -> 0x0D; -1 if `body` is not an ERRORxx reply.
int NdiErrorCode(std::string_view body);
const char* NdiErrorText(int code);

struct NdiTool {
  uint8_t handle = 0;
  bool valid = false;          // transform present
  bool missing = false;        // tool not seen (or out of volume)
  bool disabled = false;       // no data at all
  double q[4] = {1, 0, 0, 0};  // unit quaternion q0 qx qy qz (tracker frame)
  Vec3 position_mm = Vec3::Zero();
  double rms_mm = 0;
  uint32_t port_status = 0;
  uint32_t frame = 0;
};

struct NdiFrame {
  int num_tools = 0;
  std::array<NdiTool, kNdiMaxTools> tools{};
  uint16_t system_status = 0;
  const NdiTool* Find(uint8_t handle) const;
};

// Parses a BX body (after the 6-byte header, without the body CRC) for reply option 0x0001.
bool NdiParseBxBody(const uint8_t* body, size_t size, NdiFrame* frame, std::string* error);
// Parses a TX:0801 reply body (CRC already removed).
bool NdiParseTx(std::string_view body, NdiFrame* frame, std::string* error);
// Parses a PHSR reply: 2-hex count, then per entry 2-hex handle + 3-hex status.
bool NdiParsePhsr(std::string_view body, std::vector<uint8_t>* handles, std::string* error);

// Splits the bytes of the line into replies: ASCII lines (ended by CR, CRC checked) and BX
// frames (length from the header, both CRCs checked). Bytes that fit neither are dropped and
// counted; a corrupt frame or line is reported once, then the stream resyncs on the next
// plausible start.
class NdiStreamAssembler {
 public:
  enum class Kind { kAscii, kBinary, kCorrupt };
  struct Item {
    Kind kind = Kind::kCorrupt;
    std::string text;         // kAscii: body without CRC; kCorrupt: what was wrong
    std::vector<uint8_t> bx;  // kBinary: body without header and body CRC
  };

  void Feed(const uint8_t* data, size_t size);
  // The next complete item, if any.
  bool Next(Item* item);
  void Clear() { buffer_.clear(); }
  size_t buffered() const { return buffer_.size(); }
  uint64_t corrupt_items() const { return corrupt_items_; }
  uint64_t dropped_bytes() const { return dropped_bytes_; }

 private:
  void Drop(size_t n);
  std::vector<uint8_t> buffer_;
  uint64_t corrupt_items_ = 0;
  uint64_t dropped_bytes_ = 0;
};

}  // namespace tendril::devices
