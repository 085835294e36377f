/**
 * @file proc_status.hpp
 * @brief Memory figures of a process from Linux's /proc/<pid>/status (for benchmarks and
 *        load tests: VmRSS = resident now, VmHWM = peak resident).
 */
#pragma once

#include <sys/types.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace ffrs::io {

/// @brief The field `field` ("VmRSS:", "VmHWM:") of /proc/<pid>/status [MiB], or -1 when the
/// process is gone or the field is missing.
inline double proc_status_mib(pid_t pid, const char* field) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(field, 0) == 0) {
      std::istringstream is(line.substr(std::strlen(field)));
      double kb = 0;
      is >> kb;
      return kb / 1024.0;
    }
  }
  return -1.0;
}

/// @brief Peak resident set size of this process [MiB] (VmHWM), or -1 when unknown.
inline double peak_rss_mib() { return proc_status_mib(getpid(), "VmHWM:"); }

}  // namespace ffrs::io
