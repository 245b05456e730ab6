#pragma once
// The record merge after the last tick (Recorder::Write, launch/recorder.cc) sorts and writes the
// topic files on two threads: by then the nodes have left both cores.

#include <cstddef>
#include <functional>

namespace hpp {

// Calls job(i, worker) once for every i in [0, n): the calling thread is worker 0, one helper
// thread worker 1, and each takes the next index when it is free (so list the largest jobs
// first). Returns when every job is done; then rethrows the exception of the lowest index that
// threw, if any.
void RunOnTwoWorkers(std::size_t n, const std::function<void(std::size_t i, int worker)>& job);

}  // namespace hpp
