// OutputFile and the tools' outputs never destroy what they should not and never leave half a
// file behind: devices, FIFOs and links, modes and owners, signals, several outputs, inputs.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <grp.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "path_test_support.hpp"
#include "process_scratch.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/source_location.hpp"
#include "tool_runner.hpp"

namespace fs = std::filesystem;
using qpath::OutputFile;
using qpath::test::run_tool;
using qpath::test::source_path;
using qpath::test::tool;

namespace {

// A fresh, empty folder for one test.
fs::path scratch(const std::string& name) {
  const fs::path dir = qpath::test::process_scratch("out") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  return qpath::read_text_file(p.string());
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}

void write_and_commit(const std::string& path, const std::string& text) {
  OutputFile out(path);
  out.write(text);
  out.commit();
}

}  // namespace

TEST_CASE("OutputFile: a regular file is replaced whole, and kept when not committed") {
  const fs::path dir = scratch("regular");
  const fs::path target = dir / "a.csv";
  write_text(target, "old\n");
  {
    OutputFile out(target.string());
    out.write("half");
  }  // destroyed without commit: the old file stays, no temporary is left
  CHECK(slurp(target) == "old\n");
  CHECK(entries(dir) == 1);
  write_and_commit(target.string(), "new\n");
  CHECK(slurp(target) == "new\n");
  CHECK(entries(dir) == 1);
}

TEST_CASE("OutputFile: atomic for a regular file or a link to one; /dev/null discards") {
  const fs::path dir = scratch("atomic");
  write_text(dir / "target.csv", "old\n");
  fs::create_symlink(dir / "target.csv", dir / "link.csv");
  fs::create_symlink("/dev/null", dir / "null");
  REQUIRE(::mkfifo((dir / "pipe").c_str(), 0600) == 0);
  for (const fs::path& file : {dir / "new.csv", dir / "target.csv", dir / "link.csv"}) {
    OutputFile out(file.string());
    INFO(file);
    CHECK(out.atomic());
    CHECK_FALSE(out.discards());
  }
  for (const fs::path& file : {fs::path("/dev/null"), dir / "null"}) {
    OutputFile out(file.string());
    INFO(file);
    CHECK_FALSE(out.atomic());
    CHECK(out.discards());
  }
  {
    OutputFile out("-");
    CHECK_FALSE(out.atomic());
    CHECK_FALSE(out.discards());
  }
  std::thread reader([&] { slurp(dir / "pipe"); });
  {
    OutputFile out((dir / "pipe").string());
    CHECK_FALSE(out.atomic());
    CHECK_FALSE(out.discards());
  }
  reader.join();
}

TEST_CASE("OutputFile: /dev/null and other devices are written into, never replaced") {
  write_and_commit("/dev/null", "nothing\n");
  struct stat st {};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE("OutputFile: a FIFO is written into and stays a FIFO") {
  const fs::path dir = scratch("fifo");
  const fs::path fifo = dir / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  write_and_commit(fifo.string(), "through the pipe\n");
  reader.join();
  CHECK(received == "through the pipe\n");
  struct stat st {};
  REQUIRE(::lstat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  CHECK(entries(dir) == 1);
}

TEST_CASE("tools: a FIFO output of a run refused before it opened it gets its end") {
  // The reader of `pathc bad.yaml -o fifo` waited for ever: the input was refused before the
  // output was opened (a shell's '>' opens it first). Now it reads nothing and ends; so too
  // when a flag is refused (as CLI11 parses them, or where it stops before -o), and when
  // merge-sweep refuses its shards.
  const fs::path dir = scratch("fifo_refused");
  const fs::path fifo = dir / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  struct Run {
    std::string command;  // "FIFO" stands for the FIFO's name
    int exit_code;
  };
  const std::string no_shard = (dir / "no_such_shard.csv").string();
  for (const Run& run : std::vector<Run>{
           {tool("pathc") + " - -o FIFO", 2},
           {tool("pathcheck") + " - --speed 5 -o FIFO", 2},
           {tool("pathsim") + " - -o FIFO", 2},
           {tool("pathc") + " - --speed 5 -o /dev/null --fitted FIFO", 2},
           {tool("pathc") + " - --step -1 -o FIFO", 2},
           {tool("pathc") + " - --no-such-flag -o FIFO", 2},
           {tool("pathc") + " - --step --output=FIFO", 2},  // (CLI11 stops at --step)
           {tool("pathsim") + " - --speed 1e9 -o FIFO", 2},
           {tool("pathsim") + " - --speed 8 --vehicle no_such_vehicle.yaml -o FIFO", 2},
           {tool("pathcheck") + " - --accel-max nan --profile-out FIFO", 2},
           {tool("pathcheck") + " - --rate 0 --trajectory FIFO", 2},
           {source_path("share/cluster/merge-sweep") + " -o FIFO " + no_shard, 1}}) {
    std::string received = "unread";
    std::atomic<bool> done{false};
    std::thread reader([&] {
      received = slurp(fifo);
      done = true;
    });
    // (The reader waits in open() before the tool runs: the tool's release finds it there.)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::string command = run.command;
    command.replace(command.find("FIFO"), 4, fifo.string());
    const auto r = run_tool(command, "commands:\n  - straight: {length_m: -5}\n");
    CHECK(r.exit_code == run.exit_code);
    for (int i = 0; i < 200 && !done; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    INFO(run.command);
    CHECK(done);
    if (!done) ::close(::open(fifo.c_str(), O_WRONLY | O_NONBLOCK));  // (not to hang the test)
    reader.join();
    CHECK(received.empty());
  }
}

TEST_CASE("OutputFile: a symbolic link is followed; the link stays and its file is replaced") {
  const fs::path dir = scratch("link");
  fs::create_directories(dir / "real");
  write_text(dir / "real" / "data.csv", "old\n");
  fs::create_symlink("real/data.csv", dir / "link.csv");
  write_and_commit((dir / "link.csv").string(), "new\n");
  CHECK(fs::is_symlink(dir / "link.csv"));
  CHECK(slurp(dir / "real" / "data.csv") == "new\n");
  // A dangling link: the file it names is created.
  fs::create_symlink("real/fresh.csv", dir / "dangling.csv");
  write_and_commit((dir / "dangling.csv").string(), "fresh\n");
  CHECK(fs::is_symlink(dir / "dangling.csv"));
  CHECK(slurp(dir / "real" / "fresh.csv") == "fresh\n");
  CHECK(entries(dir / "real") == 2);
}

TEST_CASE("OutputFile: a replaced file keeps its mode and owner; a new one follows the umask") {
  const fs::path dir = scratch("mode");
  const fs::path secret = dir / "secret.csv";
  write_text(secret, "old\n");
  REQUIRE(::chmod(secret.c_str(), 0600) == 0);
  const bool root = ::geteuid() == 0;
  if (root) REQUIRE(::chown(secret.c_str(), 4321, 4321) == 0);
  write_and_commit(secret.string(), "new\n");
  struct stat st {};
  REQUIRE(::stat(secret.c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0600);
  if (root) CHECK(st.st_uid == 4321);

  const mode_t previous = ::umask(027);
  write_and_commit((dir / "new.csv").string(), "x\n");
  ::umask(previous);
  REQUIRE(::stat((dir / "new.csv").c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0640);
}

TEST_CASE("OutputFile: a file the user may not write is refused, as the shell's '>' refuses it") {
  // chmod 444 on one's own file in one's own folder: the rename would replace it (only the
  // folder's write bit counts for that). Root may write any file, so as root the check runs in
  // a child that has become an ordinary user (nobody, 65534), owning the folder and the file.
  const fs::path dir = scratch("readonly");
  const fs::path mine = dir / "mine.csv";
  write_text(mine, "PROTECTED\n");
  REQUIRE(::chmod(mine.c_str(), 0444) == 0);
  const bool root = ::geteuid() == 0;
  if (root) {
    REQUIRE(::chown(dir.c_str(), 65534, 65534) == 0);
    REQUIRE(::chown(mine.c_str(), 65534, 65534) == 0);
  }
  const pid_t child = ::fork();
  if (child == 0) {
    if (root && (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)) {
      ::_exit(3);
    }
    try {
      OutputFile out(mine.string());
      ::_exit(1);  // opened: it would have been replaced
    } catch (const qpath::InputError& e) {
      const std::string message = e.what();
      const bool says = message.find(mine.string()) != std::string::npos &&
                        message.find("read-only") != std::string::npos &&
                        message.find("Permission denied") != std::string::npos;
      ::_exit(says ? 0 : 2);
    }
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(slurp(mine) == "PROTECTED\n");
  CHECK(entries(dir) == 1);  // no temporary file left
  // A writable file of the same folder is still replaced.
  REQUIRE(::chmod(mine.c_str(), 0644) == 0);
  write_and_commit(mine.string(), "new\n");
  CHECK(slurp(mine) == "new\n");
}

TEST_CASE("tools: a write-protected output file is refused with exit 2 and kept") {
  // As root, the tool runs as nobody (setpriv), for whom the file is read-only.
  const bool root = ::geteuid() == 0;
  if (root && !fs::exists("/usr/bin/setpriv")) {
    WARN("skipped: running as root without setpriv");
    return;
  }
  const fs::path dir = scratch("cli_readonly");
  const fs::path mine = dir / "mine.csv";
  write_text(mine, "PROTECTED\n");
  REQUIRE(::chmod(mine.c_str(), 0444) == 0);
  std::string pathc = tool("pathc"), script = source_path("paths/circle.yaml"), as_user;
  if (root) {
    // Nobody may not see into the build tree (a checkout in a 0700 folder): the tool, its
    // library and the script are copied where nobody can read them.
    const fs::path copies = dir / "tool";
    fs::create_directories(copies);
    fs::copy_file(pathc, copies / "pathc");
    const fs::path library = fs::path(QPATH_BINARY_DIR) / "lib/libqpath.so.0";
    if (fs::exists(library)) {  // (a static build has none)
      fs::copy_file(fs::canonical(library), copies / "libqpath.so.0");
    }
    fs::copy_file(script, copies / "circle.yaml");
    for (const fs::path& p : {dir, copies}) ::chmod(p.c_str(), 0755);
    pathc = "env LD_LIBRARY_PATH=" + copies.string() + " " + (copies / "pathc").string();
    script = (copies / "circle.yaml").string();
    REQUIRE(::chown(dir.c_str(), 65534, 65534) == 0);
    REQUIRE(::chown(mine.c_str(), 65534, 65534) == 0);
    as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  }
  const auto r = run_tool(as_user + pathc + " " + script + " -q -o " + mine.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains(mine.string() + ": read-only file, not replaced: "
                                                    "Permission denied"));
  CHECK(slurp(mine) == "PROTECTED\n");
  CHECK(entries(dir) == (root ? 2 : 1));  // (and the copies' folder)
}

TEST_CASE("OutputFile: a name as long as the file system allows still works") {
  const fs::path dir = scratch("long");
  const fs::path target = dir / std::string(250, 'n');
  write_and_commit(target.string(), "long\n");
  CHECK(slurp(target) == "long\n");
  CHECK(entries(dir) == 1);
}

TEST_CASE("OutputFile: a signal that ends the process leaves no temporary file and the old file") {
  // Ctrl-C, kill, a closed terminal, Ctrl-\ (SIGQUIT left a 284 MB temporary file) and a reader
  // gone from a pipe.
  for (const int signal : {SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGPIPE}) {
    const fs::path dir = scratch("signal" + std::to_string(signal));
    const fs::path target = dir / "out.csv";
    write_text(target, "old\n");
    const pid_t child = ::fork();
    if (child == 0) {
      const struct rlimit no_core {};  // (SIGQUIT's default action dumps core)
      ::setrlimit(RLIMIT_CORE, &no_core);
      ::signal(signal, SIG_DFL);  // as in a tool (the test framework has handlers of its own)
      OutputFile out(target.string());
      out.write("half a file");
      ::raise(signal);
      ::_exit(0);  // not reached: the default action ends the process
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == signal);
    CHECK(slurp(target) == "old\n");
    CHECK(entries(dir) == 1);
  }
}

TEST_CASE("is_standard_output: every name of standard output, and no other") {
  const fs::path dir = scratch("stdout");
  const fs::path file = dir / "out.csv";
  write_text(file, "");
  CHECK(qpath::is_standard_output("-"));
  CHECK(qpath::is_standard_output("/dev/stdout"));
  CHECK(qpath::is_standard_output("/dev/fd/1"));
  CHECK(qpath::is_standard_output("/proc/self/fd/1"));
  CHECK_FALSE(qpath::is_standard_output("/dev/stderr"));
  CHECK_FALSE(qpath::is_standard_output("/dev/fd/2"));
  CHECK_FALSE(qpath::is_standard_output(""));
  CHECK_FALSE(qpath::is_standard_output(file.string()));
  CHECK_FALSE(qpath::is_standard_output((dir / "new.csv").string()));
  // With standard output redirected to the file, the file's names are standard output.
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  REQUIRE(saved >= 0);
  const int fd = ::open(file.c_str(), O_WRONLY);
  REQUIRE(fd >= 0);
  REQUIRE(::dup2(fd, STDOUT_FILENO) == STDOUT_FILENO);
  ::close(fd);
  fs::create_symlink("out.csv", dir / "link.csv");
  const bool by_name = qpath::is_standard_output(file.string());
  const bool by_link = qpath::is_standard_output((dir / "link.csv").string());
  const bool other = qpath::is_standard_output((dir / "new.csv").string());
  // ... and /dev/null never is (it keeps nothing).
  const int null = ::open("/dev/null", O_WRONLY);
  REQUIRE(null >= 0);
  REQUIRE(::dup2(null, STDOUT_FILENO) == STDOUT_FILENO);
  ::close(null);
  const bool dev_null = qpath::is_standard_output("/dev/null");
  REQUIRE(::dup2(saved, STDOUT_FILENO) == STDOUT_FILENO);
  ::close(saved);
  CHECK(by_name);
  CHECK(by_link);
  CHECK_FALSE(other);
  CHECK_FALSE(dev_null);
}

TEST_CASE("same_file and refuse_overwriting_inputs") {
  const fs::path dir = scratch("same");
  write_text(dir / "a.yaml", "a");
  fs::create_symlink("a.yaml", dir / "b.yaml");
  CHECK(qpath::same_file((dir / "a.yaml").string(), (dir / "b.yaml").string()));
  CHECK_FALSE(qpath::same_file((dir / "a.yaml").string(), (dir / "new.csv").string()));
  CHECK_FALSE(qpath::same_file("-", "-"));
  CHECK_THROWS_WITH(
      qpath::refuse_overwriting_inputs({(dir / "b.yaml").string()}, {(dir / "a.yaml").string()}),
      Catch::Contains("is also an input"));
}

TEST_CASE("tools: an output that is an input is refused, nothing is written") {
  const fs::path dir = scratch("cli_input");
  fs::copy_file(source_path("paths/circle.yaml"), dir / "circle.yaml");
  const std::string before = slurp(dir / "circle.yaml");
  const auto r = run_tool(tool("pathc") + " " + (dir / "circle.yaml").string() + " -o " +
                          (dir / "circle.yaml").string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("is also an input") != std::string::npos);
  CHECK(slurp(dir / "circle.yaml") == before);
}

TEST_CASE("tools: when one of several outputs fails, none is replaced") {
  const fs::path dir = scratch("cli_multi");
  write_text(dir / "on.csv", "previous\n");
  const auto sim = run_tool(tool("pathsim") + " " + source_path("paths/circle.yaml") +
                            " --speed 5 --compare -o " + (dir / "on.csv").string() +
                            " --output-off " + (dir / "missing" / "off.csv").string());
  CHECK(sim.exit_code == 2);
  CHECK(slurp(dir / "on.csv") == "previous\n");
  const auto fit =
      run_tool(tool("pathc") + " " + source_path("paths/race_track.yaml") + " --vehicle " +
               source_path("share/vehicles/hummingbird.yaml") + " --speed 8 --fitted " +
               (dir / "on.csv").string() + " -o " + (dir / "missing" / "path.csv").string());
  CHECK(fit.exit_code == 2);
  CHECK(slurp(dir / "on.csv") == "previous\n");
  CHECK(entries(dir) == 1);
  // An output whose write fails only at the end (a small file on a full disk, here /dev/full):
  // the table was replaced before the envelope failed (an audit), the fitted script too.
  const auto sweep =
      run_tool(tool("pathsim") + " " + source_path("paths/circle.yaml") +
               " --sweep speed=5,7 -q -o " + (dir / "on.csv").string() + " --envelope /dev/full");
  CHECK(sweep.exit_code == 2);
  CHECK(slurp(dir / "on.csv") == "previous\n");
  const auto small =
      run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") +
               " --speed 5 --step 1 --fitted " + (dir / "on.csv").string() + " -o /dev/full");
  CHECK(small.exit_code == 2);
  CHECK(slurp(dir / "on.csv") == "previous\n");
  CHECK(entries(dir) == 1);
}

TEST_CASE("commit_together: a write error in any output replaces none of them") {
  const fs::path dir = scratch("together");
  write_text(dir / "a.csv", "old a\n");
  {
    OutputFile a((dir / "a.csv").string()), full("/dev/full");
    a.write("new a\n");
    full.write("bytes\n");  // (buffered: the error comes when they are flushed)
    CHECK_THROWS_AS(qpath::commit_together({&a, nullptr, &full}), qpath::InputError);
  }
  CHECK(slurp(dir / "a.csv") == "old a\n");
  CHECK(entries(dir) == 1);
  {
    OutputFile a((dir / "a.csv").string()), b((dir / "b.csv").string());
    a.write("new a\n");
    b.write("new b\n");
    qpath::commit_together({&a, &b});
  }
  CHECK(slurp(dir / "a.csv") == "new a\n");
  CHECK(slurp(dir / "b.csv") == "new b\n");
}

TEST_CASE("tools: a full stderr never aborts; writing --help to a full stdout is an error") {
  const auto quiet = run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") +
                              " --no-output 2>/dev/full; echo \"status $?\"");
  // The tool's own stderr went to /dev/full; the shell's echo reports its status.
  CHECK(quiet.out.find("status 0") != std::string::npos);
  const auto help = run_tool(tool("pathc") + " --help >/dev/full; echo \"status $?\"");
  CHECK(help.out.find("status 2") != std::string::npos);
}

TEST_CASE("tools: --version on every tool") {
  for (const char* name : {"pathc", "pathcheck", "pathsim"}) {
    const auto r = run_tool(tool(name) + " --version");
    CHECK(r.exit_code == 0);
    CHECK(r.out.find(std::string(name) + " (qpath) ") == 0);
  }
}
