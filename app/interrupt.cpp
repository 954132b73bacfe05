#include "app/interrupt.hpp"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

#include "engine/io/files.hpp"

namespace egompc::app {

namespace {

std::mutex note_mutex;
std::function<std::string()>& note() {
  static std::function<std::string()> n;
  return n;
}

sigset_t interrupt_signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGHUP);
  return s;
}

void watch() {
  const sigset_t s = interrupt_signals();
  int sig = 0;
  while (sigwait(&s, &sig) != 0) {
  }
  const int removed = engine::remove_tracked_temp_paths();
  std::string line = std::string("\negompc: interrupted (") + (sig == SIGINT ? "Ctrl-C" : strsignal(sig)) + ")";
  if (removed > 0) line += "; " + std::to_string(removed) + " unfinished file(s) removed";
  {
    std::lock_guard<std::mutex> lock(note_mutex);
    if (note()) {
      const std::string n = note()();
      if (!n.empty()) line += "; " + n;
    }
  }
  line += "\n";
  // write(2), not stdio: another thread may hold stderr's lock mid-line.
  (void)!::write(2, line.data(), line.size());
  std::_Exit(128 + sig);
}

}  // namespace

void install_interrupt_handling() {
  const sigset_t s = interrupt_signals();
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
  std::thread(watch).detach();
}

void set_interrupt_note(std::function<std::string()> n) {
  std::lock_guard<std::mutex> lock(note_mutex);
  note() = std::move(n);
}

}  // namespace egompc::app
