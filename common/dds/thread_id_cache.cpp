// Debian's Fast DDS 2.9.1 is built with its assertions on. Every operation on a reader's proxy
// of a matched writer (src/cpp/rtps/reader/WriterProxy.cpp, SHOULD_DEBUG_LINUX) asserts that
// the calling thread holds the reader's lock, and asks the kernel for the thread's id to do so:
// syscall(__NR_gettid), 269,204 system calls in a lockstep run of the paper pentagon, and about
// an eighth of the swarm's CPU time (README, Benchmarks). A thread's id never changes, so every
// program of the runtime answers that one call from a per-thread cache: the executable's own
// syscall() (the dynamic linker looks there first) for the library's, with every other call
// passed on to the C library's. erc_dds makes the linker take this file into each program.
#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>

#include <atomic>
#include <cstdarg>

namespace {

thread_local long cached_thread_id = 0;

using SyscallFn = long (*)(long, ...);

// Not a function-local static: its guard waits with a futex through syscall() itself.
std::atomic<SyscallFn> c_library_syscall_fn{nullptr};

SyscallFn c_library_syscall() {
  SyscallFn f = c_library_syscall_fn.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
    c_library_syscall_fn.store(f, std::memory_order_release);
  }
  return f;
}

// A forked child's only thread has an id of its own.
[[maybe_unused]] const int reset_in_child = pthread_atfork(nullptr, nullptr, [] { cached_thread_id = 0; });

}  // namespace

extern "C" long syscall(long number, ...) {
  if (number == SYS_gettid) {
    if (cached_thread_id == 0) cached_thread_id = c_library_syscall()(SYS_gettid);
    return cached_thread_id;
  }
  // The kernel takes at most six arguments, all in registers: pass six on, as the C library does.
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& x : a) x = va_arg(args, long);
  va_end(args);
  return c_library_syscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}
