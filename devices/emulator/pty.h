// Device side of a pseudo-terminal for the emulators: posix_openpt, with the slave held open
// by the emulator too, so the line stays up between client sessions and the client's termios
// settings (raw mode, baud) can be read back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace tendril::emulator {

class Pty {
 public:
  Pty() = default;
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  bool Open(std::string* error);
  void Close();
  const std::string& slave_path() const { return slave_path_; }
  // Waits up to timeout_ms, then reads what the client wrote; 0 on timeout, -1 on error.
  int Read(uint8_t* buffer, size_t capacity, int timeout_ms);
  // Writes everything (the kernel buffers up to a few KiB); false on error.
  bool Write(const uint8_t* data, size_t size);
  // Baud rate the client configured on its end (0 if unknown).
  int ClientBaud() const;
  // True while the client has its end in raw mode (no ICANON, no ECHO, no ICRNL).
  bool ClientRaw() const;
  // Discards what the client sent and what was not yet read.
  void Flush();

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

}  // namespace tendril::emulator
