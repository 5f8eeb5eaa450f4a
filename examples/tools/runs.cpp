// aegsbfn-runs: repetitions of a learning experiment on one machine. Runs
// the learning program --program (aegsbfn-standup, aegsbfn-stamping or any
// other of the project's learning programs, found beside this program or
// in the build tree's example folders; or a path) once per (seed, method),
// at most --jobs at a time, each into OUT/<method>/seed-NNN (the layout
// aegsbfn-aggregate and aegsbfn-plot read, and the one
// examples/tools/slurm_array.sh produces on a cluster). A run whose folder
// already holds summary.json is skipped, so a stopped sweep is continued by
// running the same command again (unfinished folders are started afresh
// after being moved aside to <folder>.incomplete-<pid>). Arguments after
// `--` go to every run.
//
//   aegsbfn-runs --program aegsbfn-standup --seeds 0-19 --methods ae,a --jobs 2 --out runs/standup
//   aegsbfn-runs --program aegsbfn-stamping --seeds 0-19 --methods ae,a --out runs/stamping
//
// Exit status: 0 when every run succeeded, 1 when any failed, 2 on bad flags.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/cli_numbers.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<unsigned> parseSeeds(const std::string& text) {
  std::vector<unsigned> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const auto dash = part.find('-');
    try {
      std::size_t used = 0;
      if (dash == std::string::npos) {
        out.push_back(unsigned(std::stoul(part, &used)));
        if (used != part.size()) throw std::invalid_argument(part);
      } else {
        const unsigned a = unsigned(std::stoul(part.substr(0, dash)));
        const unsigned b = unsigned(std::stoul(part.substr(dash + 1), &used));
        if (used != part.size() - dash - 1 || b < a) throw std::invalid_argument(part);
        for (unsigned s = a; s <= b; ++s) out.push_back(s);
      }
    } catch (const std::exception&) {
      throw std::invalid_argument("--seeds: expected a list like 0-19 or 1,4,7-9, got '" + text +
                                  "'");
    }
  }
  if (out.empty()) throw std::invalid_argument("--seeds: no seed in '" + text + "'");
  return out;
}

/// The learning program `name`: a path (it holds a '/') as given, else the
/// file of that name beside this program (an install's bin/) or in the build
/// tree's example folders next to this one's.
fs::path findProgram(const std::string& name) {
  std::error_code ec;
  if (name.find('/') != std::string::npos) {
    if (!fs::is_regular_file(name, ec))
      throw std::invalid_argument("--program: " + name + " is not a file");
    return name;
  }
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path here = ec ? fs::path(".") : self.parent_path();
  for (const char* sub : {".", "../standup", "../stamping", "../classic"}) {
    const fs::path p = here / sub / name;
    if (fs::is_regular_file(p, ec)) return p.lexically_normal();
  }
  throw std::invalid_argument("--program: no " + name + " beside " + here.string() +
                              " nor in its ../standup, ../stamping or ../classic; give its path");
}

std::string seedFolder(unsigned seed) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "seed-%03u", seed);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Runs a learning program once per (seed, method) in parallel, one folder each "
      "(OUT/<method>/seed-NNN).",
      "aegsbfn-runs");
  std::string program, seedsText = "0-19", methodsText = "ae,a", out = "runs";
  int jobs = 2;
  std::vector<std::string> extra;
  app.add_option("--program", program,
                 "the learning program: aegsbfn-standup, aegsbfn-stamping, aegsbfn-pendulum, "
                 "aegsbfn-mountaincar, aegsbfn-swingup, aegsbfn-maze, or a path")
      ->required();
  app.add_option("--seeds", seedsText, "seeds, e.g. 0-19 or 1,4,7-9")->capture_default_str();
  app.add_option("--methods", methodsText, "comma-separated --growth values (ae, a, none)")
      ->capture_default_str();
  aegsbfn::examples::addWholeNumberOption(app, "--jobs", jobs, "runs at the same time", 1, 1024);
  app.add_option("--out", out, "root folder: OUT/<method>/seed-NNN")->capture_default_str();
  app.add_option("extra", extra, "arguments after -- are passed to every run");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<unsigned> seeds;
  std::vector<std::string> methods;
  fs::path exe;
  try {
    exe = findProgram(program);
    seeds = parseSeeds(seedsText);
    std::stringstream ss(methodsText);
    for (std::string m; std::getline(ss, m, ',');) {
      if (m != "ae" && m != "a" && m != "none")
        throw std::invalid_argument("--methods: expected ae, a or none, got '" + m + "'");
      methods.push_back(m);
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "aegsbfn-runs: " << e.what() << "\n";
    return 2;
  }

  struct Run {
    std::string method;
    unsigned seed;
    fs::path dir;
  };
  // Seed-major order (ae 0, a 0, ae 1, a 1, ...): a sweep stopped early
  // leaves the same seeds done for every method, and the heavier method's
  // runs are spread over the sweep instead of all coming last.
  std::vector<Run> pending;
  for (unsigned s : seeds)
    for (const auto& m : methods) {
      const fs::path dir = fs::path(out) / m / seedFolder(s);
      if (fs::exists(dir / "summary.json")) {
        std::cout << "skip " << dir.string() << " (done)\n";
        continue;
      }
      if (fs::exists(dir))
        fs::rename(dir, dir.string() + ".incomplete-" + std::to_string(::getpid()));
      pending.push_back({m, s, dir});
    }

  std::map<pid_t, Run> running;
  int failures = 0;
  std::size_t next = 0;
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && int(running.size()) < jobs) {
      const Run& r = pending[next++];
      fs::create_directories(r.dir.parent_path());
      std::vector<std::string> args{exe.string(),           "--growth", r.method,      "--seed",
                                    std::to_string(r.seed), "--out",    r.dir.string()};
      args.insert(args.end(), extra.begin(), extra.end());
      const std::string log = r.dir.string() + ".log";
      const pid_t pid = ::fork();
      if (pid == 0) {
        std::FILE* f = std::freopen(log.c_str(), "w", stdout);
        if (f) ::dup2(::fileno(stdout), 2);
        std::vector<char*> cargs;
        for (auto& a : args) cargs.push_back(a.data());
        cargs.push_back(nullptr);
        ::execv(cargs[0], cargs.data());
        std::perror("execv");
        ::_exit(127);
      }
      if (pid < 0) {
        std::perror("fork");
        return 1;
      }
      std::cout << "start " << r.dir.string() << " (log " << log << ")\n" << std::flush;
      running.emplace(pid, r);
    }
    int status = 0;
    const pid_t done = ::wait(&status);
    if (done < 0) break;
    const auto it = running.find(done);
    if (it == running.end()) continue;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) ++failures;
    std::cout << (ok ? "done  " : "FAIL  ") << it->second.dir.string() << "\n" << std::flush;
    running.erase(it);
  }
  std::cout << pending.size() - std::size_t(failures) << " of " << pending.size()
            << " runs finished\n";
  return failures ? 1 : 0;
}
