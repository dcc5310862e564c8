// Checksums of the two prototype links (docs/docs/DEVICES.md): CRC-16/ARC for the NDI Combined API
// and maxon's CRC-CCITT for MAXON SERIAL V2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace tendril::devices {

// CRC-16/ARC: poly 0x8005 reflected (0xA001), init 0, no final xor. "123456789" -> 0xBB3D.
uint16_t Crc16Arc(const uint8_t* data, size_t size, uint16_t crc = 0);
uint16_t Crc16Arc(std::string_view text);

// CRC-CCITT (poly 0x1021, init 0, MSB first) as maxon defines it for MAXON SERIAL V2: over the
// 16-bit words (len << 8 | opcode), the little-endian data words, then one zero word.
// `data` holds 2 * len_words bytes.
uint16_t Msv2Crc(uint8_t opcode, uint8_t len_words, const uint8_t* data);

}  // namespace tendril::devices
