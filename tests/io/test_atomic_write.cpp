#include <catch2/catch.hpp>

#include <cerrno>
#include <csignal>
#include <string>
#include <system_error>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "aegsbfn/io/atomic_file.hpp"
#include "aegsbfn/io/checkpoint_directory.hpp"
#include "aegsbfn/io/network_checkpoint.hpp"
#include "io_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using Fault = test::FaultInjectingFileSystem;
using Net = GaussianSoftmaxNetwork<2, 1, double>;

namespace {
std::vector<std::uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}
}  // namespace

TEST_CASE("writeFileAtomically replaces the file and leaves no temp file", "[io][atomic]") {
  test::ScratchDir dir("atomic");
  const auto path = dir / "a.bin";
  io::writeFileAtomically(path, bytesOf("first"));
  io::writeFileAtomically(path, bytesOf("second version"));
  CHECK(io::readFileBytes(path) == bytesOf("second version"));
  CHECK(dir.files() == std::vector<std::string>{"a.bin"});
}

TEST_CASE("injected write/fsync/close/rename failures: error, old file intact, no temp",
          "[io][atomic]") {
  test::ScratchDir dir("faults");
  const auto path = dir / "ckpt.aegc";
  const Net good = test::makeRandomNetwork<Net>(2, 1, 4, 1);
  io::saveNetworkCheckpoint(path, good);
  const auto oldBytes = io::readFileBytes(path);
  const Net next = test::makeRandomNetwork<Net>(2, 1, 9, 2);

  struct Case {
    Fault::Op op;
    int err;
    int nth;
    const char* step;
  };
  const Case cases[] = {{Fault::Op::Create, ENOSPC, 1, "cannot create"},
                        {Fault::Op::Write, ENOSPC, 1, "write"},
                        {Fault::Op::Write, EIO, 5, "write"},
                        {Fault::Op::Fsync, EIO, 1, "fsync"},
                        {Fault::Op::Fsync, ENOSPC, 1, "fsync"},
                        {Fault::Op::Close, EIO, 1, "close"},
                        {Fault::Op::Rename, EIO, 1, "rename"},
                        {Fault::Op::Rename, ENOSPC, 1, "rename"}};
  for (const Case& c : cases) {
    INFO("op " << int(c.op) << " errno " << c.err << " call " << c.nth);
    Fault fs;
    fs.failOn(c.op, c.err, c.nth);
    try {
      io::saveNetworkCheckpoint(path, next, {}, fs);
      FAIL("no error reported");
    } catch (const std::system_error& e) {
      CHECK(e.code().value() == c.err);
      CHECK_THAT(e.what(), Catch::Contains(c.step));
    }
    CHECK(io::readFileBytes(path) == oldBytes);
    CHECK(dir.files() == std::vector<std::string>{"ckpt.aegc"});
    Net reloaded = test::makeRandomNetwork<Net>(2, 1, 1, 7);
    io::loadNetworkCheckpoint(path, reloaded);
    CHECK(reloaded.units() == good.units());
  }
}

TEST_CASE("a failed directory fsync after the rename is reported", "[io][atomic]") {
  test::ScratchDir dir("dirsync");
  const auto path = dir / "x.bin";
  Fault fs;
  fs.failOn(Fault::Op::Fsync, EIO, 2);  // the first fsync is the file's, the second the folder's
  CHECK_THROWS_WITH(
      io::writeFileAtomically(path, bytesOf("data"), fs),
      Catch::Contains("fsync of directory") && Catch::Contains("durability unconfirmed"));
  CHECK(io::readFileBytes(path) == bytesOf("data"));
  CHECK(dir.files() == std::vector<std::string>{"x.bin"});
}

TEST_CASE("temp files are unique and in the target's directory", "[io][atomic]") {
  test::ScratchDir dir("tempnames");
  Fault fs;
  io::writeFileAtomically(dir / "f.bin", bytesOf("1"), fs);
  io::writeFileAtomically(dir / "f.bin", bytesOf("2"), fs);
  REQUIRE(fs.created.size() == 2);
  CHECK(fs.created[0] != fs.created[1]);
  for (const auto& t : fs.created) {
    CHECK(std::filesystem::path(t).parent_path() == dir.path());
    CHECK(t.ends_with(".tmp"));
  }
}

TEST_CASE("a refused non-finite save leaves the previous file and creates no temp file",
          "[io][atomic]") {
  test::ScratchDir dir("nonfinite");
  const auto path = dir / "ckpt.aegc";
  Net net = test::makeRandomNetwork<Net>(2, 1, 4, 3);
  io::saveNetworkCheckpoint(path, net);
  const auto oldBytes = io::readFileBytes(path);
  net.weights(1)(0) = std::numeric_limits<double>::quiet_NaN();
  Fault fs;
  try {
    io::saveNetworkCheckpoint(path, net, {}, fs);
    FAIL("saved a NaN weight");
  } catch (const io::CheckpointError& e) {
    CHECK(e.source() == path.string());
    CHECK_THAT(e.field(), Catch::StartsWith("network.unit[1].weights[0] = nan"));
  }
  CHECK(fs.created.empty());
  CHECK(io::readFileBytes(path) == oldBytes);
  CHECK(dir.files() == std::vector<std::string>{"ckpt.aegc"});
}

TEST_CASE("a writer killed mid-save leaves the old checkpoint loadable, startup cleans up",
          "[io][atomic]") {
  test::ScratchDir dir("kill");
  const Net good = test::makeRandomNetwork<Net>(2, 1, 4, 5);
  {
    io::CheckpointDirectory ckpts(dir.path());
    ckpts.save(1, io::encodeNetworkCheckpoint(good));
  }
  const Net next = test::makeRandomNetwork<Net>(2, 1, 30, 6);
  const auto nextBytes = io::encodeNetworkCheckpoint(next);
  for (const std::size_t killAfter : {std::size_t(1), nextBytes.size() / 2, nextBytes.size() - 1}) {
    INFO("SIGKILL after " << killAfter << " of " << nextBytes.size() << " bytes");
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      Fault fs;
      std::size_t written = 0;
      fs.afterWrite = [&](std::size_t k) {
        written += k;
        if (written >= killAfter) ::raise(SIGKILL);
      };
      io::CheckpointDirectory ckpts(dir.path(), {}, fs);
      ckpts.save(2, nextBytes);
      ::_exit(0);  // not reached
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    REQUIRE(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == SIGKILL);

    // The orphan temp file is there, the new checkpoint is not.
    std::size_t temps = 0;
    for (const auto& f : dir.files()) temps += f.ends_with(".tmp");
    CHECK(temps == 1);
    const auto latest = io::findLatestValidCheckpoint(dir.path());
    REQUIRE(latest);
    CHECK(latest->filename() == "checkpoint-0000000001.aegc");
    Net loaded = test::makeRandomNetwork<Net>(2, 1, 1, 9);
    io::loadNetworkCheckpoint(*latest, loaded);
    CHECK(io::checkpointCore(io::encodeNetworkCheckpoint(loaded)) ==
          io::checkpointCore(io::encodeNetworkCheckpoint(good)));

    io::CheckpointDirectory restarted(dir.path());
    CHECK(restarted.tempFilesRemovedAtStart() == 1);
    CHECK(dir.files() == std::vector<std::string>{"checkpoint-0000000001.aegc"});
  }
}

TEST_CASE("retention keeps the last K plus best", "[io][retention]") {
  test::ScratchDir dir("retention");
  io::CheckpointDirectory ckpts(dir.path(), {3, "run"});
  for (std::uint64_t trial : {10, 20, 30, 40, 50}) {
    const Net net = test::makeRandomNetwork<Net>(2, 1, Index(trial / 10), trial);
    ckpts.save(trial, io::encodeNetworkCheckpoint(net, {trial, trial * 100}));
    if (trial == 20) ckpts.saveBest(io::encodeNetworkCheckpoint(net, {trial, trial * 100}));
  }
  CHECK(dir.files() == std::vector<std::string>{"run-0000000030.aegc", "run-0000000040.aegc",
                                                "run-0000000050.aegc", "run-best.aegc"});
  const io::Checkpoint best = io::decodeCheckpoint(io::readFileBytes(ckpts.bestPath()), "best");
  CHECK(best.header.trials == 20);
  CHECK_THROWS_WITH(io::CheckpointDirectory(dir.path(), {1, "run"}),
                    Catch::Contains("keepLast must be >= 2, got 1"));
}

TEST_CASE("findLatestValidCheckpoint skips damaged newer files", "[io][retention]") {
  test::ScratchDir dir("latest");
  io::CheckpointDirectory ckpts(dir.path());
  for (std::uint64_t trial : {1, 2, 3})
    ckpts.save(trial, io::encodeNetworkCheckpoint(test::makeRandomNetwork<Net>(2, 1, 3, trial),
                                                  {trial, 0}));
  // Damage the newest (bit flip) and make the second newest a short file.
  auto newest = io::readFileBytes(ckpts.pathFor(3));
  newest[newest.size() / 2] ^= 0x10;
  io::writeFileAtomically(ckpts.pathFor(3), newest);
  auto second = io::readFileBytes(ckpts.pathFor(2));
  second.resize(40);
  io::writeFileAtomically(ckpts.pathFor(2), second);
  std::vector<std::string> why;
  const auto latest =
      io::findLatestValidCheckpoint(dir.path(), io::validateCheckpointContainer, &why);
  REQUIRE(latest);
  CHECK(*latest == ckpts.pathFor(1));
  REQUIRE(why.size() == 2);
  CHECK_THAT(why[0],
             Catch::Contains("checkpoint-0000000003.aegc") && Catch::Contains("CRC-32 mismatch"));
  CHECK_THAT(why[1], Catch::Contains("checkpoint-0000000002.aegc"));
  // A full-decode validator (typed) also works.
  const auto typed =
      io::findLatestValidCheckpoint(dir.path(), [](auto bytes, const std::string& src) {
        (void)io::decodeNetworkCheckpoint<Net>(bytes, src);
      });
  CHECK(typed == latest);
  test::ScratchDir empty("latest-empty");
  CHECK_FALSE(io::findLatestValidCheckpoint(empty.path()));
}
