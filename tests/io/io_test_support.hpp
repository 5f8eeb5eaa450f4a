// io_test_support.hpp - helpers shared by the io tests: a fault-injecting
// FileSystem, a scratch directory, and seeded networks with non-trivial
// per-unit state.
#pragma once

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/io/file_system.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn::test {

/// Forwards to the real system calls, except that the n-th call (1-based)
/// of the chosen operation fails with the chosen errno, and an optional hook
/// runs after every successful write.
class FaultInjectingFileSystem final : public io::FileSystem {
 public:
  enum class Op { None, Create, Write, Fsync, Close, Rename, OpenDirectory };

  void failOn(Op op, int err, int nth = 1) {
    op_ = op;
    err_ = err;
    nth_ = nth;
    seen_ = 0;
  }
  std::function<void(std::size_t bytesWritten)> afterWrite;
  std::vector<std::string> created;  ///< every path given to createExclusive

  int createExclusive(const std::string& path) override {
    created.push_back(path);
    if (hit(Op::Create)) return -err_;
    return real_.createExclusive(path);
  }
  int openForRead(const std::string& path) override { return real_.openForRead(path); }
  int openDirectory(const std::string& path) override {
    if (hit(Op::OpenDirectory)) return -err_;
    return real_.openDirectory(path);
  }
  long write(int fd, const std::uint8_t* data, std::size_t n) override {
    if (hit(Op::Write)) return -err_;
    // Short writes exercise the retry loop: at most 7 bytes per call.
    const long k = real_.write(fd, data, n < 7 ? n : 7);
    if (k > 0 && afterWrite) afterWrite(std::size_t(k));
    return k;
  }
  long read(int fd, std::uint8_t* data, std::size_t n) override { return real_.read(fd, data, n); }
  int fsync(int fd) override {
    if (hit(Op::Fsync)) return -err_;
    return real_.fsync(fd);
  }
  int close(int fd) override {
    const int r = real_.close(fd);  // the descriptor is released even when failure is injected
    if (hit(Op::Close)) return -err_;
    return r;
  }
  int rename(const std::string& from, const std::string& to) override {
    if (hit(Op::Rename)) return -err_;
    return real_.rename(from, to);
  }
  int unlink(const std::string& path) override { return real_.unlink(path); }

 private:
  bool hit(Op op) { return op == op_ && ++seen_ == nth_; }

  io::PosixFileSystem real_;
  Op op_ = Op::None;
  int err_ = 0;
  int nth_ = 1;
  int seen_ = 0;
};

/// A fresh empty directory under the system temp folder, removed at scope exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("aegsbfn-io-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& f) const { return path_ / f; }
  /// File names in the directory, sorted.
  [[nodiscard]] std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::filesystem::path path_;
};

/// A network with `units` units at random centres, random weights,
/// eligibility traces, activation traces and ages, some units removed (so
/// ids have gaps) and a refused allocation counted.
template <class Net>
Net makeRandomNetwork(Index stateDim, Index outDim, Index units, std::uint64_t seed,
                      typename Net::Params params = {}) {
  using Scalar = typename Net::ScalarType;
  RandomStream rng(seed);
  VectorX<Scalar> widths(stateDim);
  for (Index k = 0; k < stateDim; ++k) widths(k) = Scalar(rng.uniform(0.5, 4.0));
  Net net(Net::Shape::diagonal(widths), outDim, params);
  typename Net::StateVector c(stateDim);
  for (Index i = 0; i < units + 2; ++i) {
    for (Index k = 0; k < stateDim; ++k) c(k) = Scalar(rng.uniform(-1.0, 1.0));
    net.addUnit(c);
  }
  if (net.units() > 2) {
    net.removeUnit(0);
    net.removeUnit(net.units() / 2);
  }
  for (Index i = 0; i < net.units(); ++i) {
    for (Index j = 0; j < outDim; ++j) {
      net.weights(i)(j) = Scalar(rng.normal());
      net.eligibility()(i, j) = Scalar(rng.uniform(-0.5, 0.5));
    }
    net.activationTrace()(i) = Scalar(rng.uniform(0.0, 6.0));
    net.unitAgeSteps()(i) = std::int64_t(rng.below(5000));
  }
  return net;
}

}  // namespace aegsbfn::test
