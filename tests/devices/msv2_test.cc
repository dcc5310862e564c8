// MAXON SERIAL V2 framing, stuffing and CRC against bytes computed by hand (docs/docs/DEVICES.md).
#include "devices/msv2.h"

#include <gtest/gtest.h>

#include <vector>

#include "devices/crc.h"

namespace tendril::devices {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(DevicesMsv2, ReadStatuswordRequestBytes) {
  // Read 0x6041:00 of node 1: opcode 0x60, 2 words; CRC over 0x0260, 0x4101, 0x0060, 0x0000.
  EXPECT_EQ(Msv2Encode(kMsv2ReadObject, Msv2ReadObjectData(1, 0x6041, 0)),
            (Bytes{0x90, 0x02, 0x60, 0x02, 0x01, 0x41, 0x60, 0x00, 0x22, 0xD1}));
}

TEST(DevicesMsv2, DataDleIsDoubled) {
  // Write 0x60FF:00 = 0x00000990 on node 2: the 0x90 data byte is sent twice.
  EXPECT_EQ(Msv2Encode(kMsv2WriteObject, Msv2WriteObjectData(2, 0x60FF, 0, 0x990)),
            (Bytes{0x90, 0x02, 0x68, 0x04, 0x02, 0xFF, 0x60, 0x00, 0x90, 0x90, 0x09, 0x00, 0x00,
                   0xD1, 0x1A}));
}

TEST(DevicesMsv2, SoftwarePositionLimitWriteBytes) {
  // Write 0x607D:02 (max position limit) = -12345 counts on node 1: opcode 0x68, 4 words, the
  // value as INT32 little-endian; CRC over 0x0468, 0x7D01, 0x0260, 0xCFC7, 0xFFFF, 0x0000.
  EXPECT_EQ(
      Msv2Encode(kMsv2WriteObject,
                 Msv2WriteObjectData(1, 0x607D, 2, static_cast<uint32_t>(-12345))),
      (Bytes{0x90, 0x02, 0x68, 0x04, 0x01, 0x7D, 0x60, 0x02, 0xC7, 0xCF, 0xFF, 0xFF, 0x58, 0x69}));
}

TEST(DevicesMsv2, CrcMatchesHandComputedValue) {
  const Bytes d = {0x01, 0x41, 0x60, 0x00};
  EXPECT_EQ(Msv2Crc(0x60, 2, d.data()), 0xD122);
}

TEST(DevicesMsv2, DecodesStuffedReplyAcrossFragments) {
  // Read reply: no error, value 0x00000637; then a write with DLE in the data.
  Bytes stream = {0x90, 0x02, 0x00, 0x04, 0x00, 0x00, 0x00,
                  0x00, 0x37, 0x06, 0x00, 0x00, 0x99, 0xCA};
  const Bytes w = Msv2Encode(kMsv2WriteObject, Msv2WriteObjectData(2, 0x60FF, 0, 0x990));
  stream.insert(stream.end(), w.begin(), w.end());
  Msv2Decoder dec;
  std::vector<Msv2Frame> frames;
  for (uint8_t b : stream) {
    size_t used = 0;
    Msv2Frame f;
    std::string error;
    const auto r = dec.Feed(&b, 1, &used, &f, &error);
    ASSERT_NE(r, Msv2Decoder::Result::kCorrupt) << error;
    if (r == Msv2Decoder::Result::kFrame) frames.push_back(f);
  }
  ASSERT_EQ(frames.size(), 2u);
  uint32_t abort_code = 1, value = 0;
  std::string error;
  ASSERT_TRUE(Msv2ParseReadReply(frames[0], &abort_code, &value, &error)) << error;
  EXPECT_EQ(abort_code, 0u);
  EXPECT_EQ(value, 0x637u);
  EXPECT_EQ(frames[1].opcode, kMsv2WriteObject);
  EXPECT_EQ(frames[1].data, Msv2WriteObjectData(2, 0x60FF, 0, 0x990));
}

TEST(DevicesMsv2, BadCrcIsReportedAndNextFrameDecodes) {
  Bytes bad = Msv2Encode(kMsv2ReadObject, Msv2ReadObjectData(1, 0x6041, 0));
  bad[4] ^= 0x01;
  const Bytes good = Msv2Encode(kMsv2ReadObject, Msv2ReadObjectData(3, 0x6064, 0));
  Bytes stream = {0x55, 0x90};  // garbage and a lone DLE before the start
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), good.begin(), good.end());
  Msv2Decoder dec;
  size_t pos = 0;
  int corrupt = 0, ok = 0;
  while (pos < stream.size()) {
    size_t used = 0;
    Msv2Frame f;
    std::string error;
    const auto r = dec.Feed(stream.data() + pos, stream.size() - pos, &used, &f, &error);
    pos += used;
    if (r == Msv2Decoder::Result::kCorrupt) ++corrupt;
    if (r == Msv2Decoder::Result::kFrame) {
      ++ok;
      EXPECT_EQ(f.data[0], 3);
    }
  }
  EXPECT_EQ(corrupt, 1);
  EXPECT_EQ(ok, 1);
}

}  // namespace
}  // namespace tendril::devices
