#include "devices/ndi_protocol.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "devices/crc.h"

namespace tendril::devices {
namespace {

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Parses `n` hex digits at text[pos]; false if short or not hex.
bool ParseHex(std::string_view text, size_t pos, size_t n, uint32_t* value) {
  if (pos + n > text.size()) return false;
  uint32_t v = 0;
  for (size_t i = 0; i < n; ++i) {
    const int d = HexDigit(text[pos + i]);
    if (d < 0) return false;
    v = v << 4 | static_cast<uint32_t>(d);
  }
  *value = v;
  return true;
}

// Parses a signed decimal field of `n` chars ("+12345") at text[pos].
bool ParseSigned(std::string_view text, size_t pos, size_t n, double* value) {
  if (pos + n > text.size() || n < 2) return false;
  const char sign = text[pos];
  if (sign != '+' && sign != '-') return false;
  long v = 0;
  for (size_t i = 1; i < n; ++i) {
    const char c = text[pos + i];
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  *value = sign == '-' ? -static_cast<double>(v) : static_cast<double>(v);
  return true;
}

// Printable form of received bytes for error messages (at most 40 characters).
std::string Quote(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (s.size() > 40) out += "...";
  return "'" + out + "'";
}

uint16_t U16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }
uint32_t U32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
float F32(const uint8_t* p) {
  const uint32_t bits = U32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

}  // namespace

std::string Hex4(uint16_t v) {
  char buf[5];
  std::snprintf(buf, sizeof buf, "%04X", v);
  return buf;
}

std::string NdiFrameCommand(std::string_view command) {
  std::string out(command);
  out += Hex4(Crc16Arc(command));
  out += '\r';
  return out;
}

bool NdiCheckReply(std::string_view line, std::string* body, std::string* error) {
  uint32_t crc = 0;
  if (line.size() < 4 || !ParseHex(line, line.size() - 4, 4, &crc)) {
    *error = "reply without CRC: " + Quote(line);
    return false;
  }
  const std::string_view b = line.substr(0, line.size() - 4);
  const uint16_t expected = Crc16Arc(b);
  if (expected != crc) {
    *error = "reply CRC " + std::string(line.substr(line.size() - 4)) + " != computed " +
             Hex4(expected) + " in " + Quote(line);
    return false;
  }
  body->assign(b);
  return true;
}

int NdiErrorCode(std::string_view body) {
  uint32_t code = 0;
  if (body.size() != 7 || body.substr(0, 5) != "ERROR" || !ParseHex(body, 5, 2, &code)) return -1;
  return static_cast<int>(code);
}

const char* NdiErrorText(int code) {
  switch (code) {
    case 0x01:
      return "invalid command";
    case 0x02:
      return "command too long";
    case 0x03:
      return "command too short";
    case 0x04:
      return "bad CRC in command";
    case 0x05:
      return "command timed out";
    case 0x06:
      return "COMM setup failed";
    case 0x07:
      return "wrong parameter count";
    case 0x08:
      return "invalid port handle";
    case 0x0C:
      return "invalid in current mode";
    case 0x0D:
      return "no tool";
    case 0x0E:
      return "port handle not initialized";
    case 0x0F:
      return "port handle not enabled";
    case 0x10:
      return "system not initialized";
    case 0x11:
      return "TSTOP failed";
    case 0x12:
      return "TSTART failed";
    case 0x13:
      return "PINIT failed";
    case 0x23:
      return "parameter out of range";
    case 0x2B:
      return "port handle not allocated";
    case 0x2C:
      return "port unoccupied";
    case 0x2D:
      return "all port handles allocated";
    case 0x42:
      return "device not present";
    default:
      return "unknown error";
  }
}

const NdiTool* NdiFrame::Find(uint8_t handle) const {
  for (int i = 0; i < num_tools; ++i) {
    if (tools[i].handle == handle) return &tools[i];
  }
  return nullptr;
}

bool NdiParseBxBody(const uint8_t* body, size_t size, NdiFrame* frame, std::string* error) {
  *frame = NdiFrame();
  size_t pos = 0;
  auto need = [&](size_t n, const char* what) {
    if (pos + n <= size) return true;
    *error = "BX body of " + std::to_string(size) + " bytes ends inside " + what;
    return false;
  };
  if (!need(1, "the handle count")) return false;
  const int count = body[pos++];
  if (count > kNdiMaxTools) {
    *error =
        "BX reports " + std::to_string(count) + " handles; at most " + std::to_string(kNdiMaxTools);
    return false;
  }
  for (int i = 0; i < count; ++i) {
    NdiTool& t = frame->tools[i];
    if (!need(2, "a handle header")) return false;
    t.handle = body[pos];
    const uint8_t status = body[pos + 1];
    pos += 2;
    t.valid = status == kHandleValid;
    t.missing = status == kHandleMissing;
    t.disabled = status == kHandleDisabled;
    if (!t.valid && !t.missing && !t.disabled) {
      *error = "BX handle " + Hex4(t.handle).substr(2) + " has unknown status 0x" +
               Hex4(status).substr(2);
      return false;
    }
    if (t.valid) {
      if (!need(32, "a transform")) return false;
      float v[8];
      for (int k = 0; k < 8; ++k) v[k] = F32(body + pos + 4 * k);
      pos += 32;
      for (int k = 0; k < 4; ++k) t.q[k] = v[k];
      t.position_mm = Vec3(v[4], v[5], v[6]);
      t.rms_mm = v[7];
    }
    if (!t.disabled) {
      if (!need(8, "port status and frame number")) return false;
      t.port_status = U32(body + pos);
      t.frame = U32(body + pos + 4);
      pos += 8;
    }
  }
  frame->num_tools = count;
  if (!need(2, "the system status")) return false;
  frame->system_status = U16(body + pos);
  pos += 2;
  if (pos != size) {
    *error = "BX body has " + std::to_string(size - pos) + " bytes after the system status";
    return false;
  }
  return true;
}

bool NdiParseTx(std::string_view body, NdiFrame* frame, std::string* error) {
  *frame = NdiFrame();
  uint32_t count = 0;
  if (!ParseHex(body, 0, 2, &count) || count > kNdiMaxTools) {
    *error = "TX reply does not start with a handle count: " + Quote(body);
    return false;
  }
  size_t pos = 2;
  for (uint32_t i = 0; i < count; ++i) {
    NdiTool& t = frame->tools[i];
    uint32_t handle = 0;
    if (!ParseHex(body, pos, 2, &handle)) {
      *error = "TX handle " + std::to_string(i + 1) + " unreadable in " + Quote(body);
      return false;
    }
    t.handle = static_cast<uint8_t>(handle);
    pos += 2;
    const std::string_view rest = body.substr(pos);
    if (rest.substr(0, 8) == "DISABLED") {
      t.disabled = true;
      pos += 8;
    } else if (rest.substr(0, 10) == "UNOCCUPIED") {
      t.disabled = true;
      pos += 10;
    } else {
      if (rest.substr(0, 7) == "MISSING") {
        t.missing = true;
        pos += 7;
      } else {
        double v[8];
        const size_t widths[8] = {6, 6, 6, 6, 7, 7, 7, 6};
        for (int k = 0; k < 8; ++k) {
          if (!ParseSigned(body, pos, widths[k], &v[k])) {
            *error = "TX transform field " + std::to_string(k + 1) + " of handle " +
                     Hex4(t.handle).substr(2) + " unreadable in " + Quote(body.substr(pos));
            return false;
          }
          pos += widths[k];
        }
        t.valid = true;
        for (int k = 0; k < 4; ++k) t.q[k] = v[k] / 1e4;
        t.position_mm = Vec3(v[4], v[5], v[6]) / 100.0;
        t.rms_mm = v[7] / 1e4;
      }
      uint32_t port = 0, frame_no = 0;
      if (!ParseHex(body, pos, 8, &port) || !ParseHex(body, pos + 8, 8, &frame_no)) {
        *error = "TX port status / frame number unreadable in " + Quote(body.substr(pos));
        return false;
      }
      t.port_status = port;
      t.frame = frame_no;
      pos += 16;
    }
    if (pos >= body.size() || body[pos] != '\n') {
      *error = "TX handle entry not ended by LF in " + Quote(body);
      return false;
    }
    ++pos;
  }
  frame->num_tools = static_cast<int>(count);
  uint32_t sys = 0;
  if (!ParseHex(body, pos, 4, &sys) || pos + 4 != body.size()) {
    *error = "TX system status unreadable in " + Quote(body.substr(pos));
    return false;
  }
  frame->system_status = static_cast<uint16_t>(sys);
  return true;
}

bool NdiParsePhsr(std::string_view body, std::vector<uint8_t>* handles, std::string* error) {
  handles->clear();
  uint32_t count = 0;
  if (!ParseHex(body, 0, 2, &count) || body.size() != 2 + 5 * count) {
    *error = "PHSR reply malformed: " + Quote(body);
    return false;
  }
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t h = 0, status = 0;
    if (!ParseHex(body, 2 + 5 * i, 2, &h) || !ParseHex(body, 4 + 5 * i, 3, &status)) {
      *error = "PHSR entry " + std::to_string(i + 1) + " malformed: " + Quote(body);
      return false;
    }
    handles->push_back(static_cast<uint8_t>(h));
  }
  return true;
}

void NdiStreamAssembler::Feed(const uint8_t* data, size_t size) {
  buffer_.insert(buffer_.end(), data, data + size);
}

void NdiStreamAssembler::Drop(size_t n) {
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n));
}

bool NdiStreamAssembler::Next(Item* item) {
  while (!buffer_.empty()) {
    const uint8_t b0 = buffer_[0];
    if (b0 == kNdiBxMagic0) {
      // Binary frame: magic, u16 length, u16 header CRC, body, u16 body CRC.
      if (buffer_.size() < 2) return false;
      if (buffer_[1] != kNdiBxMagic1) {
        Drop(1);
        ++dropped_bytes_;
        continue;
      }
      if (buffer_.size() < 6) return false;
      const uint16_t len = U16(&buffer_[2]);
      const uint16_t hcrc = U16(&buffer_[4]);
      if (Crc16Arc(buffer_.data(), 4) != hcrc || len > kNdiMaxBxBody) {
        // Not a header after all: skip the magic and rescan.
        item->kind = Kind::kCorrupt;
        item->text = "BX header CRC mismatch (length field " + std::to_string(len) + ")";
        Drop(2);
        dropped_bytes_ += 2;
        ++corrupt_items_;
        return true;
      }
      const size_t total = static_cast<size_t>(len) + 8;
      if (buffer_.size() < total) return false;
      const uint16_t bcrc = U16(&buffer_[6 + len]);
      if (Crc16Arc(&buffer_[6], len) != bcrc) {
        item->kind = Kind::kCorrupt;
        item->text = "BX body CRC " + Hex4(bcrc) + " != computed " +
                     Hex4(Crc16Arc(&buffer_[6], len)) + " (" + std::to_string(len) + " bytes)";
        Drop(total);
        dropped_bytes_ += total;
        ++corrupt_items_;
        return true;
      }
      item->kind = Kind::kBinary;
      item->text.clear();
      item->bx.assign(buffer_.begin() + 6, buffer_.begin() + 6 + len);
      Drop(total);
      return true;
    }
    if ((b0 >= 0x20 && b0 < 0x7F) || b0 == '\n') {
      // ASCII reply up to CR; a BX magic or a non-text byte inside means it was garbage.
      size_t i = 0;
      bool text = true;
      for (; i < buffer_.size(); ++i) {
        const uint8_t c = buffer_[i];
        if (c == '\r') break;
        if (!((c >= 0x20 && c < 0x7F) || c == '\n') || i >= kNdiMaxAsciiReply) {
          text = false;
          break;
        }
      }
      if (text && i == buffer_.size()) return false;  // incomplete line
      if (!text) {
        Drop(i);
        dropped_bytes_ += i;
        continue;
      }
      const std::string line(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(i));
      Drop(i + 1);
      std::string body, error;
      if (NdiCheckReply(line, &body, &error)) {
        item->kind = Kind::kAscii;
        item->text = body;
      } else {
        item->kind = Kind::kCorrupt;
        item->text = error;
        ++corrupt_items_;
      }
      item->bx.clear();
      return true;
    }
    Drop(1);
    ++dropped_bytes_;
  }
  return false;
}

}  // namespace tendril::devices
