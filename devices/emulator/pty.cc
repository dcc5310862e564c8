#include "devices/emulator/pty.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace tendril::emulator {

Pty::~Pty() { Close(); }

bool Pty::Open(std::string* error) {
  Close();
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    *error = std::string("emulator: posix_openpt failed: ") + std::strerror(errno);
    Close();
    return false;
  }
  char name[128];
  if (ptsname_r(master_, name, sizeof name) != 0) {
    *error = std::string("emulator: ptsname failed: ") + std::strerror(errno);
    Close();
    return false;
  }
  slave_path_ = name;
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_ < 0) {
    *error = "emulator: cannot open " + slave_path_ + ": " + std::strerror(errno);
    Close();
    return false;
  }
  // A real device does not echo; raw until the client configures its end.
  termios tio{};
  tcgetattr(slave_, &tio);
  cfmakeraw(&tio);
  cfsetispeed(&tio, B9600);
  cfsetospeed(&tio, B9600);
  tcsetattr(slave_, TCSANOW, &tio);
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  return true;
}

void Pty::Close() {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

int Pty::Read(uint8_t* buffer, size_t capacity, int timeout_ms) {
  if (master_ < 0) return -1;
  pollfd p{master_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r <= 0) return r < 0 && errno != EINTR ? -1 : 0;
  const ssize_t n = ::read(master_, buffer, capacity);
  if (n < 0) return errno == EAGAIN || errno == EINTR ? 0 : -1;
  return static_cast<int>(n);
}

bool Pty::Write(const uint8_t* data, size_t size) {
  size_t done = 0;
  int spins = 0;
  while (done < size && master_ >= 0) {
    const ssize_t n = ::write(master_, data + done, size - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return false;
    } else {
      // The client is not reading: a real device would overrun; give up after ~50 ms.
      if (++spins > 50) return false;
      pollfd p{master_, POLLOUT, 0};
      ::poll(&p, 1, 1);
    }
  }
  return done == size;
}

int Pty::ClientBaud() const {
  termios tio{};
  if (slave_ < 0 || tcgetattr(slave_, &tio) != 0) return 0;
  switch (cfgetospeed(&tio)) {
    case B9600:
      return 9600;
    case B19200:
      return 19200;
    case B38400:
      return 38400;
    case B57600:
      return 57600;
    case B115200:
      return 115200;
    case B230400:
      return 230400;
    case B921600:
      return 921600;
    default:
      return 0;
  }
}

bool Pty::ClientRaw() const {
  termios tio{};
  if (slave_ < 0 || tcgetattr(slave_, &tio) != 0) return false;
  return !(tio.c_lflag & (ICANON | ECHO)) && !(tio.c_iflag & ICRNL);
}

void Pty::Flush() {
  if (master_ >= 0) tcflush(master_, TCIOFLUSH);
  if (slave_ >= 0) tcflush(slave_, TCIOFLUSH);
}

}  // namespace tendril::emulator
