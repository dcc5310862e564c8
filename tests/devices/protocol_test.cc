// NDI Combined API bytes against the documented formats (docs/docs/DEVICES.md): CRC vectors,
// command framing, BX frames built byte by byte, TX replies, and the stream assembler's resync.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "devices/crc.h"
#include "devices/ndi_protocol.h"

namespace tendril::devices {
namespace {

TEST(DevicesCrc, Crc16ArcVectorsFromDevicesMd) {
  EXPECT_EQ(Crc16Arc("123456789"), 0xBB3D);
  EXPECT_EQ(Crc16Arc("INIT:"), 0xE3A5);
  EXPECT_EQ(Crc16Arc("OKAY"), 0xA896);
  EXPECT_EQ(Crc16Arc("RESET"), 0xBE6F);
  EXPECT_EQ(Crc16Arc("COMM:50000"), 0x0048);
  EXPECT_EQ(Crc16Arc("TSTART:"), 0x5423);
  EXPECT_EQ(Crc16Arc("BX:0801"), 0x00EC);
  EXPECT_EQ(Crc16Arc("PHSR:01"), 0xE03E);
  EXPECT_EQ(Crc16Arc("TX:0801"), 0xC19B);
  EXPECT_EQ(Crc16Arc(""), 0x0000);
}

TEST(DevicesCrc, DataFollowedByItsCrcGivesZero) {
  std::vector<uint8_t> d = {'O', 'K', 'A', 'Y', 0x96, 0xA8};  // CRC appended little-endian
  EXPECT_EQ(Crc16Arc(d.data(), d.size()), 0);
}

TEST(DevicesNdi, FramesCommandsWithUppercaseHexCrc) {
  EXPECT_EQ(NdiFrameCommand("INIT:"), "INIT:E3A5\r");
  EXPECT_EQ(NdiFrameCommand("COMM:50000"), "COMM:500000048\r");
  EXPECT_EQ(NdiFrameCommand("BX:0801"), "BX:080100EC\r");
}

TEST(DevicesNdi, ChecksReplyCrcAndDecodesErrors) {
  std::string body, error;
  ASSERT_TRUE(NdiCheckReply("OKAYA896", &body, &error)) << error;
  EXPECT_EQ(body, "OKAY");
  EXPECT_FALSE(NdiCheckReply("OKAYA897", &body, &error));
  EXPECT_NE(error.find("A897"), std::string::npos) << "error quotes the received CRC: " << error;
  EXPECT_FALSE(NdiCheckReply("OK", &body, &error));
  ASSERT_TRUE(NdiCheckReply("ERROR0D8C03", &body, &error)) << error;
  EXPECT_EQ(NdiErrorCode(body), 0x0D);
  EXPECT_EQ(NdiErrorCode("OKAY"), -1);
}

// A BX reply, written out byte by byte from the layout in docs/DEVICES.md: two handles, 0x0A valid
// (identity quaternion, position (12.5, -3, 250) mm, RMS 0.25), 0x0B missing; frame 42.
std::vector<uint8_t> HandBuiltBx() {
  return {
      0xC4, 0xA5, 0x37, 0x00, 0x3B, 0x23,  // magic, length 55, header CRC 0x233B
      0x02,                                // two handles
      0x0A, 0x01,                          // handle 0A valid
      0x00, 0x00, 0x80, 0x3F,              // q0 = 1.0f
      0x00, 0x00, 0x00, 0x00,              // qx
      0x00, 0x00, 0x00, 0x00,              // qy
      0x00, 0x00, 0x00, 0x00,              // qz
      0x00, 0x00, 0x48, 0x41,              // x = 12.5f mm
      0x00, 0x00, 0x40, 0xC0,              // y = -3.0f
      0x00, 0x00, 0x7A, 0x43,              // z = 250.0f
      0x00, 0x00, 0x80, 0x3E,              // rms = 0.25f
      0x31, 0x00, 0x00, 0x00,              // port status: occupied, initialized, enabled
      0x2A, 0x00, 0x00, 0x00,              // frame 42
      0x0B, 0x02,                          // handle 0B missing
      0x01, 0x01, 0x00, 0x00,              // port status 0x101
      0x2A, 0x00, 0x00, 0x00,              // frame 42
      0x00, 0x00,                          // system status
      0x90, 0x29,                          // body CRC 0x2990
  };
}

void ExpectHandBuiltFrame(const NdiFrame& f) {
  ASSERT_EQ(f.num_tools, 2);
  const NdiTool& a = f.tools[0];
  EXPECT_EQ(a.handle, 0x0A);
  EXPECT_TRUE(a.valid);
  EXPECT_DOUBLE_EQ(a.q[0], 1.0);
  EXPECT_DOUBLE_EQ(a.position_mm.x(), 12.5);
  EXPECT_DOUBLE_EQ(a.position_mm.y(), -3.0);
  EXPECT_DOUBLE_EQ(a.position_mm.z(), 250.0);
  EXPECT_DOUBLE_EQ(a.rms_mm, 0.25);
  EXPECT_EQ(a.port_status, 0x31u);
  EXPECT_EQ(a.frame, 42u);
  const NdiTool& b = f.tools[1];
  EXPECT_EQ(b.handle, 0x0B);
  EXPECT_TRUE(b.missing);
  EXPECT_FALSE(b.valid);
  EXPECT_EQ(b.port_status, 0x101u);
  EXPECT_EQ(f.system_status, 0);
  EXPECT_EQ(f.Find(0x0B), &f.tools[1]);
}

TEST(DevicesNdi, ParsesHandBuiltBxFrame) {
  const auto bytes = HandBuiltBx();
  NdiStreamAssembler as;
  as.Feed(bytes.data(), bytes.size());
  NdiStreamAssembler::Item item;
  ASSERT_TRUE(as.Next(&item));
  ASSERT_EQ(item.kind, NdiStreamAssembler::Kind::kBinary) << item.text;
  NdiFrame f;
  std::string error;
  ASSERT_TRUE(NdiParseBxBody(item.bx.data(), item.bx.size(), &f, &error)) << error;
  ExpectHandBuiltFrame(f);
  EXPECT_FALSE(as.Next(&item));
}

TEST(DevicesNdi, RejectsTruncatedBxBodies) {
  const auto bytes = HandBuiltBx();
  NdiFrame f;
  std::string error;
  for (size_t n = 0; n < 55; ++n) {
    EXPECT_FALSE(NdiParseBxBody(bytes.data() + 6, n, &f, &error)) << n;
  }
}

TEST(DevicesNdi, ParsesTxReply) {
  const std::string tx =
      "020A+10000+00000+00000+00000+001250-000300+025000+02500000000310000002A\n"
      "0BMISSING000001010000002A\n0000";
  std::string body, error;
  ASSERT_TRUE(NdiCheckReply(tx + "D15B", &body, &error)) << error;
  NdiFrame f;
  ASSERT_TRUE(NdiParseTx(body, &f, &error)) << error;
  ExpectHandBuiltFrame(f);
}

TEST(DevicesNdi, ParsesPhsr) {
  std::vector<uint8_t> handles;
  std::string error;
  ASSERT_TRUE(NdiParsePhsr("020A0010B001", &handles, &error)) << error;
  ASSERT_EQ(handles.size(), 2u);
  EXPECT_EQ(handles[1], 0x0B);
  EXPECT_FALSE(NdiParsePhsr("030A001", &handles, &error));
}

TEST(DevicesNdi, AssemblesFragmentedAndConcatenatedInput) {
  auto bx = HandBuiltBx();
  const std::string okay = "OKAYA896\r";
  std::vector<uint8_t> stream(okay.begin(), okay.end());
  stream.insert(stream.end(), bx.begin(), bx.end());
  stream.insert(stream.end(), bx.begin(), bx.end());
  stream.insert(stream.end(), okay.begin(), okay.end());
  // One byte at a time: items appear exactly when their last byte arrives.
  NdiStreamAssembler as;
  std::vector<NdiStreamAssembler::Kind> kinds;
  NdiStreamAssembler::Item item;
  for (uint8_t b : stream) {
    as.Feed(&b, 1);
    while (as.Next(&item)) kinds.push_back(item.kind);
  }
  using K = NdiStreamAssembler::Kind;
  EXPECT_EQ(kinds, (std::vector<K>{K::kAscii, K::kBinary, K::kBinary, K::kAscii}));
  EXPECT_EQ(as.corrupt_items(), 0u);
  EXPECT_EQ(as.buffered(), 0u);
}

TEST(DevicesNdi, ResyncsAfterGarbageAndCorruptFrames) {
  auto bx = HandBuiltBx();
  auto bad = bx;
  bad[20] ^= 0x55;                                               // body CRC now wrong
  std::vector<uint8_t> stream = {0x00, 0xFF, 0xC4, 0x13, 0x0D};  // noise, a false magic
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), bx.begin(), bx.end());
  const std::string bad_line = "OKAYFFFF\r";
  stream.insert(stream.end(), bad_line.begin(), bad_line.end());
  stream.insert(stream.end(), bx.begin(), bx.end());
  NdiStreamAssembler as;
  as.Feed(stream.data(), stream.size());
  NdiStreamAssembler::Item item;
  using K = NdiStreamAssembler::Kind;
  std::vector<K> kinds;
  while (as.Next(&item)) kinds.push_back(item.kind);
  EXPECT_EQ(kinds, (std::vector<K>{K::kCorrupt, K::kBinary, K::kCorrupt, K::kBinary}));
  EXPECT_EQ(as.corrupt_items(), 2u);
  EXPECT_GT(as.dropped_bytes(), 0u);
}

TEST(DevicesNdi, CorruptHeaderDoesNotSwallowTheNextFrame) {
  auto bx = HandBuiltBx();
  auto bad = bx;
  bad[2] = 0xFF;  // length field damaged: header CRC fails
  std::vector<uint8_t> stream = bad;
  stream.insert(stream.end(), bx.begin(), bx.end());
  NdiStreamAssembler as;
  as.Feed(stream.data(), stream.size());
  NdiStreamAssembler::Item item;
  int binary = 0;
  while (as.Next(&item)) binary += item.kind == NdiStreamAssembler::Kind::kBinary;
  EXPECT_EQ(binary, 1);
}

}  // namespace
}  // namespace tendril::devices
