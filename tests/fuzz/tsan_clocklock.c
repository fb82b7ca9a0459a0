// Linked into every executable of the TSan build only (./dev test --tsan), never into a release.
// GCC 12's TSan runtime intercepts pthread_mutex_timedlock but not pthread_mutex_clocklock (glibc
// 2.30+), which std::timed_mutex::try_lock_until(steady_clock) and Fast DDS 2.9's TimedMutex /
// RecursiveTimedMutex use. TSan then never sees those mutexes being locked: it reported "unlock of
// an unlocked mutex" in every DDS process and data races on everything they protect (seen in
// StatelessWriter::send_nts, StatefulWriter::matched_reader_add, SharedMemTransport). This
// definition comes first in the symbol lookup (the executable) and locks through
// pthread_mutex_timedlock, which TSan intercepts: same mutex, same deadline.
#define _GNU_SOURCE
#include <errno.h>
#include <pthread.h>
#include <time.h>

int pthread_mutex_clocklock(pthread_mutex_t* m, clockid_t clock, const struct timespec* abstime) {
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(m, abstime);
  if (clock != CLOCK_MONOTONIC) return EINVAL;
  // The monotonic deadline as a realtime one (a realtime clock step while waiting shifts it;
  // acceptable in a test build).
  struct timespec mono, real, deadline;
  clock_gettime(CLOCK_MONOTONIC, &mono);
  clock_gettime(CLOCK_REALTIME, &real);
  long long left =
      (long long)(abstime->tv_sec - mono.tv_sec) * 1000000000LL + (abstime->tv_nsec - mono.tv_nsec);
  if (left < 0) left = 0;
  const long long t = (long long)real.tv_sec * 1000000000LL + real.tv_nsec + left;
  deadline.tv_sec = (time_t)(t / 1000000000LL);
  deadline.tv_nsec = (long)(t % 1000000000LL);
  return pthread_mutex_timedlock(m, &deadline);
}
