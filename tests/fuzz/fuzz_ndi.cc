// libFuzzer: the NDI stream assembler and the BX / TX / PHSR parsers on arbitrary bytes,
// delivered in arbitrary fragments.
#include <cstddef>
#include <cstdint>
#include <string>

#include "devices/ndi_protocol.h"

using namespace tendril::devices;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  // The first byte picks the fragment size; the rest is the line's bytes.
  const size_t chunk = 1 + data[0] % 64;
  ++data;
  --size;
  NdiStreamAssembler as;
  NdiStreamAssembler::Item item;
  NdiFrame frame;
  std::string error;
  std::vector<uint8_t> handles;
  for (size_t pos = 0; pos < size; pos += chunk) {
    as.Feed(data + pos, std::min(chunk, size - pos));
    while (as.Next(&item)) {
      if (item.kind == NdiStreamAssembler::Kind::kBinary) {
        NdiParseBxBody(item.bx.data(), item.bx.size(), &frame, &error);
      } else if (item.kind == NdiStreamAssembler::Kind::kAscii) {
        NdiParseTx(item.text, &frame, &error);
        NdiErrorCode(item.text);
        NdiParsePhsr(item.text, &handles, &error);
      }
    }
  }
  // The parsers also see raw bytes, without the assembler's CRC gate.
  NdiParseBxBody(data, size, &frame, &error);
  const std::string text(reinterpret_cast<const char*>(data), size);
  NdiParseTx(text, &frame, &error);
  NdiParsePhsr(text, &handles, &error);
  std::string body;
  NdiCheckReply(text, &body, &error);
  return 0;
}
