// aegsbfn/hardware/serial_port.hpp - SerialPort, a raw byte stream over a
// POSIX serial device (termios), and the BytePort concept that DynamixelBus
// talks through. No paper equation (docs/hardware.md, "A real bus").
//
// The port is opened raw (cfmakeraw: 8 data bits, no parity, one stop bit, no
// echo, no flow control), non-blocking; readSome() waits with poll() up to a
// timeout. A device that disappears (USB adapter unplugged, pseudo-terminal
// closed) makes readSome()/writeAll() return an error value, never throw.
//
// Thread safety: one thread per port.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"

namespace aegsbfn {

/// A byte stream with timed reads. readSome returns the number of bytes
/// read (> 0), 0 on timeout, or -1 when the device is gone.
template <class P>
concept BytePort = requires(P& p, std::span<const std::uint8_t> out, std::span<std::uint8_t> in,
                            std::chrono::microseconds timeout) {
  { p.writeAll(out) } -> std::same_as<bool>;
  { p.readSome(in, timeout) } -> std::same_as<std::ptrdiff_t>;
  p.discardInput();
};

/// The termios speed constant for a baud rate; throws for an unsupported one.
[[nodiscard]] inline speed_t termiosSpeed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    case 4000000:
      return B4000000;
    default:
      throwInvalidArgument("SerialPort", "expected a baud rate of 9600, 57600, 115200, 1000000, ",
                           "2000000, 3000000 or 4000000, got ", baud);
  }
}

class SerialPort {
 public:
  /// Opens `path` raw at `baud`.
  /// @throws std::runtime_error naming the path and the system error
  SerialPort(const std::string& path, int baud) : path_(path) {
    const speed_t speed = termiosSpeed(baud);
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0)
      throw std::runtime_error(
          concat("SerialPort: cannot open '", path, "': ", std::strerror(errno)));
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) fail("tcgetattr");
    ::cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0) fail("cfsetspeed");
    if (::tcsetattr(fd_, TCSANOW, &t) != 0) fail("tcsetattr");
    ::tcflush(fd_, TCIOFLUSH);
  }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& o) noexcept : path_(std::move(o.path_)), fd_(std::exchange(o.fd_, -1)) {}
  SerialPort& operator=(SerialPort&& o) noexcept {
    if (this != &o) {
      close();
      path_ = std::move(o.path_);
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  ~SerialPort() { close(); }

  /// Writes every byte (waiting while the driver's buffer is full); false
  /// when the device is gone.
  bool writeAll(std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t w = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (w > 0) {
        done += static_cast<std::size_t>(w);
        continue;
      }
      if (w < 0 && errno == EINTR) continue;
      if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, 100) < 0 && errno != EINTR) return false;
        if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) return false;
        continue;
      }
      return false;
    }
    return true;
  }

  /// Reads what is there, waiting up to `timeout` for the first byte.
  /// @return bytes read (> 0), 0 on timeout, -1 when the device is gone
  std::ptrdiff_t readSome(std::span<std::uint8_t> into, std::chrono::microseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    const int ms = static_cast<int>((timeout.count() + 999) / 1000);
    for (;;) {
      const int r = ::poll(&p, 1, ms);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return -1;
      if (r == 0) return 0;
      break;
    }
    if (p.revents & POLLIN) {
      const ssize_t n = ::read(fd_, into.data(), into.size());
      if (n > 0) return n;
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
      return -1;
    }
    return -1;  // POLLHUP / POLLERR without data: the device is gone
  }

  /// Drops bytes received but not read (stale answers before a request).
  void discardInput() { ::tcflush(fd_, TCIFLUSH); }

  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  [[noreturn]] void fail(const char* call) {
    const std::string what = std::strerror(errno);
    close();
    throw std::runtime_error(concat("SerialPort: ", call, " on '", path_, "': ", what));
  }
  void close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  std::string path_;
  int fd_ = -1;
};

static_assert(BytePort<SerialPort>, "SerialPort must satisfy BytePort");

}  // namespace aegsbfn
