#include "devices/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace tendril::devices {

bool BaudConstant(int baud, unsigned* speed) {
  switch (baud) {
    case 9600:
      *speed = B9600;
      return true;
    case 19200:
      *speed = B19200;
      return true;
    case 38400:
      *speed = B38400;
      return true;
    case 57600:
      *speed = B57600;
      return true;
    case 115200:
      *speed = B115200;
      return true;
    case 230400:
      *speed = B230400;
      return true;
    case 921600:
      *speed = B921600;
      return true;
    default:
      return false;
  }
}

SerialPort::~SerialPort() { Close(); }

bool SerialPort::Open(const std::string& path, int baud, std::string* error) {
  Close();
  path_ = path;
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    *error = Where() + ": cannot open: " + std::strerror(errno);
    return false;
  }
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) {
    *error = Where() + ": not a serial device (tcgetattr: " + std::strerror(errno) + ")";
    Close();
    return false;
  }
  // Raw bytes: without cfmakeraw a tty maps CR to LF and echoes (docs/docs/DEVICES.md).
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
    *error = Where() + ": cannot configure raw mode: " + std::strerror(errno);
    Close();
    return false;
  }
  if (!SetBaud(baud, error)) {
    Close();
    return false;
  }
  Flush();
  return true;
}

void SerialPort::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::SetBaud(int baud, std::string* error) {
  unsigned speed = 0;
  if (!BaudConstant(baud, &speed)) {
    *error = Where() + ": unsupported baud rate " + std::to_string(baud);
    return false;
  }
  termios tio{};
  if (fd_ < 0 || tcgetattr(fd_, &tio) != 0) {
    *error = Where() + ": cannot read line settings";
    return false;
  }
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd_, TCSADRAIN, &tio) != 0) {
    *error = Where() + ": cannot set " + std::to_string(baud) + " baud: " + std::strerror(errno);
    return false;
  }
  baud_ = baud;
  return true;
}

bool SerialPort::Write(const uint8_t* data, size_t size, std::string* error, int timeout_ms) {
  if (fd_ < 0) {
    *error = Where() + ": not open";
    return false;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      *error = Where() + ": write failed: " + std::strerror(errno);
      return false;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      *error = Where() + ": write timed out after " + std::to_string(done) + " of " +
               std::to_string(size) + " bytes";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left.count()));
  }
  return true;
}

bool SerialPort::Write(std::string_view text, std::string* error, int timeout_ms) {
  return Write(reinterpret_cast<const uint8_t*>(text.data()), text.size(), error, timeout_ms);
}

int SerialPort::Read(uint8_t* buffer, size_t capacity, int timeout_ms, std::string* error) {
  if (fd_ < 0) {
    *error = Where() + ": not open";
    return -1;
  }
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    *error = Where() + ": poll failed: " + std::strerror(errno);
    return -1;
  }
  if (r == 0) return 0;
  if (p.revents & POLLIN) {
    const ssize_t n = ::read(fd_, buffer, capacity);
    if (n > 0) return static_cast<int>(n);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    *error = Where() + (n == 0 ? ": device hung up (read 0 bytes)"
                               : ": read failed: " + std::string(std::strerror(errno)));
    return -1;
  }
  *error = Where() + ": device hung up (poll events 0x" + std::to_string(p.revents) + ")";
  return -1;
}

bool SerialPort::SendBreak(std::string* error) {
  if (fd_ < 0 || tcsendbreak(fd_, 0) != 0) {
    *error = Where() + ": cannot send break";
    return false;
  }
  return true;
}

void SerialPort::Flush() {
  if (fd_ >= 0) tcflush(fd_, TCIOFLUSH);
}

}  // namespace tendril::devices
