// Live heap bytes of the whole process, for `walkopt bench`'s peak memory.
//
// The CLI executable interposes malloc, calloc, realloc, free and the
// aligned allocators (it defines them; the dynamic linker then sends every
// library's calls there, libstdc++'s operator new, CHOLMOD, IPOPT and
// MUMPS's Fortran runtime included) and forwards them to glibc, adding and
// subtracting each block's usable size. So the counter sees every heap
// byte the solvers allocate, in any library, and nothing else: not stacks,
// thread-local storage or memory a library maps itself.
//
//   cli::ResetHeapPeak();                 // the peak := bytes in use now
//   const int64_t base = cli::HeapBytesInUse();
//   Solve(...);
//   const int64_t peak = cli::HeapPeakBytes() - base;
//
// Pitfalls: the counter is process-wide, so a peak is one solve's only when
// no other thread allocates meanwhile (bench solves on one thread). Under
// AddressSanitizer, ThreadSanitizer or MemorySanitizer, which own malloc,
// the counter is compiled out and HeapCounterAvailable() is false.
#ifndef WALKOPT_SRC_CLI_HEAP_COUNTER_H_
#define WALKOPT_SRC_CLI_HEAP_COUNTER_H_

#include <cstdint>

namespace walkopt {
namespace cli {

bool HeapCounterAvailable();
int64_t HeapBytesInUse();
int64_t HeapPeakBytes();
// Sets the peak to the bytes in use now.
void ResetHeapPeak();

}  // namespace cli
}  // namespace walkopt

#endif  // WALKOPT_SRC_CLI_HEAP_COUNTER_H_
