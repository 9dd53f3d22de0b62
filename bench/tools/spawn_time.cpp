// gr1x_spawn_time — the wall time of a whole process, start-up included:
// posix_spawn, run, waitpid; stdout and stderr to /dev/null.
//
//   build/gr1x_spawn_time 50 build/gr1x solve mb64.slugsin
//
// Prints "median M ms, min m ms, cpu median C ms, exit E (N runs)" for N
// runs (the first run, which may fault the program in from disk, is run
// once more and dropped). cpu is the child's user + system time (wait4):
// on a loaded machine it stays put while the wall time grows.
// scripts/bench_startup.sh runs it on the start-up cases.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern char** environ;

namespace {

// One run: milliseconds of wall time, of CPU time (user + system) in
// cpu_ms, and the exit code (-1 when killed).
double run_once(char** argv, int& exit_code, double& cpu_ms) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv, environ) != 0) {
    std::perror("gr1x_spawn_time: posix_spawn");
    std::exit(2);
  }
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  auto ms = [](const timeval& t) { return double(t.tv_sec) * 1e3 + double(t.tv_usec) / 1e3; };
  cpu_ms = ms(usage.ru_utime) + ms(usage.ru_stime);
  const auto end = std::chrono::steady_clock::now();
  posix_spawn_file_actions_destroy(&actions);
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return std::chrono::duration<double, std::milli>(end - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: gr1x_spawn_time RUNS PROGRAM [ARGS...]\n");
    return 2;
  }
  const int runs = std::atoi(argv[1]);
  if (runs < 1 || runs > 100000) {
    std::fprintf(stderr, "gr1x_spawn_time: RUNS must be 1..100000\n");
    return 2;
  }
  int exit_code = 0;
  double cpu = 0;
  run_once(argv + 2, exit_code, cpu);  // warm-up
  std::vector<double> ms, cpu_ms;
  for (int i = 0; i < runs; ++i) {
    ms.push_back(run_once(argv + 2, exit_code, cpu));
    cpu_ms.push_back(cpu);
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  std::printf("median %.2f ms, min %.2f ms, cpu median %.2f ms, exit %d (%d runs)\n", ms[ms.size() / 2], ms.front(),
              cpu_ms[cpu_ms.size() / 2], exit_code, runs);
  return 0;
}
