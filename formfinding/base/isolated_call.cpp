#include "formfinding/base/isolated_call.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>

#include "formfinding/base/error.h"

#if defined(__SANITIZE_ADDRESS__)
#define FF_WITH_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define FF_WITH_SANITIZER 1
#endif
#endif
#ifdef FF_WITH_SANITIZER
#include <sanitizer/common_interface_defs.h>
#endif

namespace ff {

namespace {

enum ChildExit { kFinished = 0, kOutOfMemory = 11, kThrew = 12 };

void isolateChild(std::size_t extra_address_space) {
#ifdef FF_WITH_SANITIZER
  __sanitizer_set_death_callback(nullptr);  // libFuzzer's: it would save the input as a crash
#endif
  for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
  const rlimit no_core{0, 0};  // a crash of third-party code leaves no core file behind
  ::setrlimit(RLIMIT_CORE, &no_core);
  const int null_fd = ::open("/dev/null", O_WRONLY);
  if (null_fd >= 0) ::dup2(null_fd, STDERR_FILENO);
  unsigned long long pages = 0;  // the parent's address space, as inherited
  if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(statm, "%llu", &pages) != 1) pages = 0;
    std::fclose(statm);
  }
  if (pages > 0) {
    const rlim_t limit = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + extra_address_space;
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_AS, &r);
  }
}

void writeAll(int fd, const std::string& bytes) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    p += n;
    left -= static_cast<size_t>(n);
  }
}

[[noreturn]] void runChild(const std::function<std::string()>& work, std::size_t extra, int out_fd) {
  isolateChild(extra);
  int status = kFinished;
  std::string answer;
  try {
    answer = work();
  } catch (const std::bad_alloc&) {
    status = kOutOfMemory;
  } catch (...) {
    status = kThrew;
  }
  writeAll(out_fd, answer);
  ::_exit(status);  // no atexit handlers or static destructors of the parent's state
}

}  // namespace

IsolatedResult runIsolated(const std::function<std::string()>& work, std::size_t extra_address_space) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error(std::string("cannot start a reader process: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(std::string("cannot start a reader process: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(work, extra_address_space, fds[1]);
  }
  ::close(fds[1]);
  IsolatedResult result;
  char chunk[1 << 16];
  for (;;) {  // read to the end before waiting: a full pipe would block the child
    const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    result.bytes.append(chunk, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  pid_t waited;
  do waited = ::waitpid(pid, &status, 0);
  while (waited < 0 && errno == EINTR);
  // waited != pid (SIGCHLD ignored by the host program): the answer alone must tell.
  if (waited == pid && WIFSIGNALED(status)) {
    result.outcome = IsolatedResult::Outcome::kCrashed;
    result.signal = WTERMSIG(status);
  } else if (waited == pid && WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemory) {
    result.outcome = IsolatedResult::Outcome::kOutOfMemory;
  } else if (waited == pid && WIFEXITED(status) && WEXITSTATUS(status) != kFinished) {
    result.outcome = IsolatedResult::Outcome::kThrew;
  }
  if (result.outcome != IsolatedResult::Outcome::kFinished) result.bytes.clear();
  return result;
}

}  // namespace ff
