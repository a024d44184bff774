#include "antiswing/runtime/lock_memory.hpp"

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <string_view>

namespace antiswing::runtime {

LockMemoryResult apply_lock_memory_request(const char* env_value) {
  LockMemoryResult r;
  if (env_value == nullptr || std::string_view(env_value) != "1") return r;
  r.requested = true;
  // Under a finite RLIMIT_MEMLOCK without privilege, MCL_FUTURE would make every allocation
  // past the limit fail later (a DDS participant, a thread stack): not attempted.
  rlimit lim{};
  if (::geteuid() != 0 && ::getrlimit(RLIMIT_MEMLOCK, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
    r.message = "lock_memory requested but not applied: RLIMIT_MEMLOCK is " + std::to_string(lim.rlim_cur / 1024) +
                " kB and the process is not privileged (later allocations would fail under MCL_FUTURE)";
    return r;
  }
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.applied = true;
    r.message = "lock_memory: mlockall(MCL_CURRENT | MCL_FUTURE) applied";
  } else {
    const int err = errno;
    r.message = std::string("lock_memory requested but not applied: mlockall: ") + std::strerror(err) +
                " (needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK)";
  }
  return r;
}

}  // namespace antiswing::runtime
