#include "devices/crc.h"

#include <array>

namespace tendril::devices {
namespace {

// Table of the reflected 0x8005 polynomial, one entry per byte value.
constexpr std::array<uint16_t, 256> MakeArcTable() {
  std::array<uint16_t, 256> t{};
  for (int i = 0; i < 256; ++i) {
    uint16_t c = static_cast<uint16_t>(i);
    for (int k = 0; k < 8; ++k) c = (c & 1) ? static_cast<uint16_t>((c >> 1) ^ 0xA001) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<uint16_t, 256> kArcTable = MakeArcTable();

// maxon's CalcFieldCRC step: shift one word through the register, MSB first (augmented form,
// hence the trailing zero word).
uint16_t CcittWord(uint16_t crc, uint16_t word) {
  for (uint16_t shifter = 0x8000; shifter != 0; shifter >>= 1) {
    const bool carry = crc & 0x8000;
    crc = static_cast<uint16_t>(crc << 1);
    if (word & shifter) crc = static_cast<uint16_t>(crc + 1);
    if (carry) crc ^= 0x1021;
  }
  return crc;
}

}  // namespace

uint16_t Crc16Arc(const uint8_t* data, size_t size, uint16_t crc) {
  for (size_t i = 0; i < size; ++i) crc = (crc >> 8) ^ kArcTable[(crc ^ data[i]) & 0xFF];
  return crc;
}

uint16_t Crc16Arc(std::string_view text) {
  return Crc16Arc(reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

uint16_t Msv2Crc(uint8_t opcode, uint8_t len_words, const uint8_t* data) {
  uint16_t crc = CcittWord(0, static_cast<uint16_t>(len_words << 8 | opcode));
  for (int i = 0; i < len_words; ++i) {
    crc = CcittWord(crc, static_cast<uint16_t>(data[2 * i] | data[2 * i + 1] << 8));
  }
  return CcittWord(crc, 0);
}

}  // namespace tendril::devices
