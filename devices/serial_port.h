// A serial line through POSIX termios: raw 8N1, no flow control, baud switching, reads with
// timeouts (poll), serial break. Works on real UARTs, USB-serial adapters and pseudo-terminals
// (where tcsendbreak is a no-op and baud rates are bookkeeping only).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace tendril::devices {

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens `path` raw (cfmakeraw, CLOCAL|CREAD, 8N1, no RTS/CTS, no XON/XOFF) at `baud`.
  bool Open(const std::string& path, int baud, std::string* error);
  void Close();
  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }
  int baud() const { return baud_; }

  // Changes the line speed (9600, 19200, 38400, 57600, 115200, 230400, 921600).
  bool SetBaud(int baud, std::string* error);
  // Writes all bytes, waiting up to timeout_ms for the line to accept them.
  bool Write(const uint8_t* data, size_t size, std::string* error, int timeout_ms = 200);
  bool Write(std::string_view text, std::string* error, int timeout_ms = 200);
  // Waits up to timeout_ms for input, then reads what is there (at most `capacity`).
  // Returns the byte count, 0 on timeout, -1 on hangup or error (*error says which).
  int Read(uint8_t* buffer, size_t capacity, int timeout_ms, std::string* error);
  // Holds the line in break for ~0.25 s (tcsendbreak).
  bool SendBreak(std::string* error);
  // Discards unread input and unsent output.
  void Flush();

 private:
  std::string Where() const { return "serial " + path_; }
  int fd_ = -1;
  int baud_ = 0;
  std::string path_;
};

// termios speed constant of a baud rate; false if unsupported.
bool BaudConstant(int baud, unsigned* speed);

}  // namespace tendril::devices
