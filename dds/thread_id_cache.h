#pragma once
// A per-thread cache for the gettid system call issued by Fast DDS.
//
// Debian's Fast DDS 2.9.1 is built with assertions on. Its reliable readers then check, in every
// WriterProxy operation, that the caller holds the proxy's mutex, and each check asks the kernel
// for the calling thread's id: `syscall(SYS_gettid)`, about 8 calls per sample received. Measured
// here (strace, lockstep run of the reference plant): 253 gettid calls per 20 ms tick in the grid
// process (it receives 34 asset samples per tick) and about 10 per tick in each asset process; a
// system call costs about 1.2 us on this VM (a loop of one million gettid calls).
//
// dds/thread_id_cache.cc defines `syscall` in the executable. The dynamic linker binds
// libfastrtps's calls to it (the executable comes first in symbol lookup); it answers SYS_gettid
// from a thread-local copy, filled by the first call on each thread and cleared in the child of a
// fork, and passes every other call to the C library's `syscall` unchanged. A thread's id never
// changes, so the answer is the kernel's.

namespace hpp {

// True when calls to `syscall` from shared libraries reach the cache of thread_id_cache.cc (the
// symbol is bound to this executable's definition). Referencing it also links the cache in.
bool ThreadIdCacheActive();

}  // namespace hpp
