#pragma once
/// Locked memory for a component of a graph: the launcher passes a graph file's
/// `realtime: {lock_memory: true}` to the process as ANTISWING_LOCK_MEMORY=1 (a scheduling
/// policy and the CPU affinity it can set from outside; mlockall only the process itself can
/// call). run_main() applies it before the component's body and logs what happened.
#include <string>

namespace antiswing::runtime {

/// The environment variable the launcher sets ("1": lock).
inline constexpr const char* kLockMemoryEnv = "ANTISWING_LOCK_MEMORY";

struct LockMemoryResult {
  bool requested = false;  ///< the variable was "1"
  bool applied = false;    ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  std::string message;     ///< one line for the log ("" when not requested)
};

/// Applies the request `env_value` (the variable's value, nullptr when unset): "1" calls
/// mlockall(MCL_CURRENT | MCL_FUTURE); anything else does nothing. Not attempted for an
/// unprivileged process under a finite RLIMIT_MEMLOCK (MCL_FUTURE would make later
/// allocations fail); a refusal is reported in `message`, never fatal.
LockMemoryResult apply_lock_memory_request(const char* env_value);

}  // namespace antiswing::runtime
