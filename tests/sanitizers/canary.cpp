// tandem-sanitizer-canary MODE: commits one error of the kind a sanitizer build must catch, so that a sanitized
// suite that reports nothing is known to have been watching (tests/sanitizers/CMakeLists.txt expects each report).
//   heap-overflow  reads past a heap block             (AddressSanitizer)
//   use-after-free reads a heap block after its delete (AddressSanitizer)
//   leak           loses a heap block                  (LeakSanitizer)
//   ub             overflows a signed integer          (UndefinedBehaviorSanitizer; must abort, not continue)
//   race           writes one int from two threads     (ThreadSanitizer)
#include <cstdio>
#include <cstring>
#include <thread>

namespace {

volatile int g_sink = 0;

int heap_overflow() {
  const volatile int n = 4;  // a size the compiler cannot see, so that only AddressSanitizer can catch the read
  int* a = new int[n]();
  const int v = a[n];  // one past the end
  delete[] a;
  return v;
}

int use_after_free() {
  int* volatile p = new int[8]();
  delete[] p;
  return p[2];  // the block is gone
}

int leak() {
  int* volatile p = new int[64];
  p[0] = 1;
  p = nullptr;  // the only pointer to the block is gone
  return 0;
}

int ub() {
  volatile int big = 2147483647;
  const int r = big + 1;  // signed overflow
  std::printf("canary: continued after undefined behaviour (%d)\n", r);
  return 0;
}

int race() {
  int x = 0;
  std::thread t([&x] { x = 1; });
  x = 2;  // unsynchronised with the thread's write
  t.join();
  g_sink = x;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* mode = argc > 1 ? argv[1] : "";
  if (std::strcmp(mode, "heap-overflow") == 0) return heap_overflow();
  if (std::strcmp(mode, "use-after-free") == 0) return use_after_free();
  if (std::strcmp(mode, "leak") == 0) return leak();
  if (std::strcmp(mode, "ub") == 0) return ub();
  if (std::strcmp(mode, "race") == 0) return race();
  std::fprintf(stderr, "usage: tandem-sanitizer-canary heap-overflow|use-after-free|leak|ub|race (got '%s')\n", mode);
  return 2;
}
