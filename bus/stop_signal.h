#pragma once
// Stop requests by signal, for the launcher and for every node process (issue #12).
//
// InstallStopSignalHandlers makes SIGINT, SIGTERM and SIGHUP only set a process-wide flag and
// remember the signal; the loops poll StopRequested(): the launcher's supervision loop, the
// lockstep gate while it waits for inputs (at least once per wall second), the lockstep and
// in-process tick loops before every tick, the real-time loop after every tick. A stopped node
// then ends like a finished one (its record shard flushed, its statistics written with the
// stop, its DDS participant deleted so that no shared-memory file outlives it) and exits
// 128 + signal, as a shell reports a process killed by that signal.
namespace hpp {

void InstallStopSignalHandlers();
bool StopRequested();
// Signal that requested the stop (SIGINT / SIGTERM / SIGHUP), 0 if none.
int StopSignal();
// Clears the flag (tests, or a launcher that runs several scenarios).
void ResetStopRequest();
// Sets the flag as a signal would (tests; a loop that must stop the others).
void RequestStop(int signal);

}  // namespace hpp
