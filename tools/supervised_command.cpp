// SPDX-License-Identifier: Apache-2.0
#include "tools/supervised_command.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "sim/external/child_process.h"
#include "sim/external/estimator_call_watch.h"

namespace driftlab {

namespace {

volatile sig_atomic_t watched_child = 0;
volatile sig_atomic_t passed_on = 0;

void pass_on(int signal) {
  passed_on = signal;
  if (watched_child > 0) ::kill(static_cast<pid_t>(watched_child), signal);
}

// Why the child ended, when it did not end by finishing the command.
std::string fault_line(const EstimatorCallWatch& watch, int status, const std::string& overran, double limit_s) {
  const std::string in_flight = call_in_flight(watch);
  char text[160];
  if (!overran.empty()) {
    std::snprintf(text, sizeof text, " did not return within its timeout_s (%g s); driftlab stopped it", limit_s);
    return "driftlab: " + overran + text;
  }
  if (WIFSIGNALED(status)) {
    std::snprintf(text, sizeof text, "killed by signal %d (%s)", WTERMSIG(status), ::strsignal(WTERMSIG(status)));
    return "driftlab: " + (in_flight.empty() ? std::string("the command (no estimator call in flight)") : in_flight) + " ended driftlab: " +
           text + "; the run has no result";
  }
  const int code = WEXITSTATUS(status);
  if (watch.finished.load()) {
    std::snprintf(text, sizeof text, "driftlab: the process exited with status %d after the command had ended with %d", code,
                  watch.exit_code.load());
    return text + std::string(" (an exit handler of an estimator's library?); the result is not trusted");
  }
  std::snprintf(text, sizeof text, "exited (status %d) before the command finished", code);
  return "driftlab: " + (in_flight.empty() ? std::string("the process") : in_flight) + " " + text +
         (in_flight.empty() ? " with no estimator call in flight (a plugin's thread or exit handler?)" : ": a plugin may not end driftlab") +
         "; the run has no result";
}

// Waits for the child, at most `ms`, by its pidfd (else a short sleep).
void wait_a_while(int pidfd, int ms) {
  if (pidfd >= 0) {
    pollfd p{pidfd, POLLIN, 0};
    ::poll(&p, 1, ms);
  } else {
    ::usleep(static_cast<useconds_t>(std::min(ms, 20)) * 1000);
  }
}

}  // namespace

int run_supervised(const std::function<int()>& command, const std::function<void(const std::string&)>& on_fault) {
  // Under a debugger one process is easier to follow: DRIFTLAB_UNWATCHED=1 runs the command in this one.
  const char* unwatched = std::getenv("DRIFTLAB_UNWATCHED");
  if (unwatched && std::string(unwatched) == "1") return command();
  EstimatorCallWatch* watch = make_shared_call_watch();
  std::fflush(nullptr);  // the child must not write the parent's buffered output again
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {  // no second process to be had: the command runs unwatched
    release_call_watch(watch);
    return command();
  }
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);
    set_call_watch(watch);
    become_subreaper();
    const int code = command();
    kill_stray_children();
    std::fflush(nullptr);
#if defined(__SANITIZE_ADDRESS__)
    __lsan_do_leak_check();  // what the skipped exit would have checked (a leak ends the process here, unfinished)
#endif
    watch->exit_code.store(code);
    watch->finished.store(true);
    // The libraries' exit handlers would only write to copies of the
    // parent's pages (12 ms of copying, measured): the command is done.
    ::_exit(code);
  }

  watched_child = child;
  struct sigaction forward {}, previous[3];
  forward.sa_handler = pass_on;
  ::sigemptyset(&forward.sa_mask);
  const int passed[3] = {SIGINT, SIGTERM, SIGHUP};
  for (int i = 0; i < 3; ++i) ::sigaction(passed[i], &forward, &previous[i]);
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, child, 0));
  int status = 0;
  std::string overran;
  double limit_s = 0.0;
  while (true) {
    const pid_t ended = ::waitpid(child, &status, WNOHANG);
    if (ended == child || (ended < 0 && errno != EINTR)) break;
    if (call_overran(*watch, monotonic_seconds())) {
      overran = call_in_flight(*watch);
      limit_s = watch->limit_s.load();
      ::kill(child, SIGKILL);
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      break;
    }
    wait_a_while(pidfd, 100);
  }
  if (pidfd >= 0) ::close(pidfd);
  for (int i = 0; i < 3; ++i) ::sigaction(passed[i], &previous[i], nullptr);
  watched_child = 0;

  int code = 1;
  const bool finished = watch->finished.load() && WIFEXITED(status) && WEXITSTATUS(status) == watch->exit_code.load();
  if (finished) {
    code = watch->exit_code.load();
  } else if (passed_on != 0 && WIFSIGNALED(status) && WTERMSIG(status) == passed_on) {
    // Interrupted by the user (or a CI's time limit): end as an unwatched command would, by the signal.
    release_call_watch(watch);
    ::signal(passed_on, SIG_DFL);
    ::raise(passed_on);
    code = 128 + passed_on;
    return code;
  } else {
    on_fault(fault_line(*watch, status, overran, limit_s));
  }
  release_call_watch(watch);
  // The parent ends here: it has nothing to tear down, and the libraries'
  // exit handlers (the renderer's among them) cost more than the fork did.
  std::fflush(nullptr);
  ::_exit(code);
}

}  // namespace driftlab
