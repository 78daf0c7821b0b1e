/*! \file sanitizer_canary.cpp
 *  Deliberately faulty on request: run only by scripts/run_sanitizers.sh's self-test, which
 *  checks that each fault leaves a sanitizer report that fails the run (and that a clean run
 *  leaves none). Not a test of the package and not built by catkin.
 *
 *  Usage: sanitizer_canary none|heap-overflow|leak|signed-overflow
 */

#include <climits>
#include <cstring>
#include <iostream>

namespace {

char* volatile leaked = nullptr;  // volatile: the compiler may not drop the allocation

__attribute__((noinline)) void leak() {
  leaked = new char[64];
  std::memset(leaked, 1, 64);
  leaked = nullptr;
}

__attribute__((noinline)) int heapOverflow(int index) {
  char* buffer = new char[8];
  std::memset(buffer, 0, 8);
  const int value = buffer[index];  // index 8: one past the end
  delete[] buffer;
  return value;
}

__attribute__((noinline)) int signedOverflow(int value) { return value + 1; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: sanitizer_canary none|heap-overflow|leak|signed-overflow\n";
    return 2;
  }
  const char* fault = argv[1];
  volatile int sink = 0;
  if (std::strcmp(fault, "heap-overflow") == 0) {
    sink = heapOverflow(8);
  } else if (std::strcmp(fault, "leak") == 0) {
    leak();
  } else if (std::strcmp(fault, "signed-overflow") == 0) {
    sink = signedOverflow(INT_MAX);
  } else if (std::strcmp(fault, "none") != 0) {
    std::cerr << "unknown fault " << fault << "\n";
    return 2;
  }
  return sink == 0 ? 0 : 1;
}
