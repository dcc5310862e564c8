// libFuzzer: the MAXON SERIAL V2 decoder and reply parsers on arbitrary bytes in fragments,
// and encode -> decode round trips.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "devices/msv2.h"

using namespace tendril::devices;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0] % 32;
  ++data;
  --size;
  Msv2Decoder dec;
  Msv2Frame frame;
  std::string error;
  for (size_t pos = 0; pos < size; pos += chunk) {
    const size_t n = std::min(chunk, size - pos);
    size_t off = 0;
    while (off < n) {
      size_t used = 0;
      const auto r = dec.Feed(data + pos + off, n - off, &used, &frame, &error);
      off += used;
      if (r == Msv2Decoder::Result::kFrame) {
        uint32_t a = 0, v = 0;
        Msv2ParseReadReply(frame, &a, &v, &error);
        Msv2ParseWriteReply(frame, &a, &error);
      }
      if (used == 0) break;
    }
  }
  // Whatever the bytes, encoding them as data and decoding gives them back.
  std::vector<uint8_t> payload(data, data + std::min<size_t>(size & ~size_t{1}, 2 * kMsv2MaxWords));
  const std::vector<uint8_t> wire = Msv2Encode(size ? data[0] : 0, payload);
  Msv2Decoder back;
  size_t used = 0;
  if (back.Feed(wire.data(), wire.size(), &used, &frame, &error) != Msv2Decoder::Result::kFrame ||
      frame.data != payload) {
    std::abort();
  }
  return 0;
}
