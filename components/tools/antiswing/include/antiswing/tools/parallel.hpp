#pragma once
/// Runs independent work items on a few threads: the envelope's cases (`antiswing eval
/// --envelope --jobs N`, `antiswing tune --envelope --jobs N`). Each case builds its own
/// composed graph, so cases share nothing but the read-only graph setup cache; results are
/// stored by index and combined in index order, so every figure is the same for any N.
#include <functional>

namespace antiswing::tools {

/// Calls f(0) .. f(n - 1), each once, on min(jobs, n) threads (jobs <= 1: in this thread, in
/// order). Returns when all calls returned; rethrows the first exception after every thread
/// has stopped (the indices not yet started are skipped).
void parallel_for(int n, int jobs, const std::function<void(int)>& f);

}  // namespace antiswing::tools
