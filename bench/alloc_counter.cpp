#include "alloc_counter.hpp"

#include <cxxabi.h>
#include <execinfo.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

namespace beacon_landing {
namespace bench {
namespace {

std::atomic<std::uint64_t> g_allocations{0};
std::atomic<bool> g_tracing{false};
thread_local bool t_in_tracer = false;

constexpr int kDepth = 10;
constexpr int kMaxStacks = 256;
struct Stack {
  void* frames[kDepth];
  int depth;
  std::uint64_t count;
  std::uint64_t bytes;
};
Stack g_stacks[kMaxStacks];  // fixed storage: the tracer itself must not allocate
int g_stack_count = 0;

void record(std::size_t size) {
  if (!g_tracing.load(std::memory_order_relaxed) || t_in_tracer) return;
  t_in_tracer = true;
  void* frames[kDepth + 2];
  const int n = backtrace(frames, kDepth + 2);
  // Skip record() and operator new themselves.
  const int skip = std::min(n, 2);
  Stack candidate{};
  candidate.depth = n - skip;
  std::memcpy(candidate.frames, frames + skip, sizeof(void*) * static_cast<size_t>(candidate.depth));
  bool found = false;
  for (int i = 0; i < g_stack_count && !found; ++i) {
    Stack& s = g_stacks[i];
    if (s.depth == candidate.depth &&
        std::memcmp(s.frames, candidate.frames, sizeof(void*) * static_cast<size_t>(s.depth)) == 0) {
      ++s.count;
      s.bytes += size;
      found = true;
    }
  }
  if (!found && g_stack_count < kMaxStacks) {
    candidate.count = 1;
    candidate.bytes = size;
    g_stacks[g_stack_count++] = candidate;
  }
  t_in_tracer = false;
}

void* allocate(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  record(size);
  void* p = std::malloc(size == 0 ? 1 : size);
  if (!p) throw std::bad_alloc();
  return p;
}

void* allocateAligned(std::size_t size, std::size_t alignment) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  record(size);
  void* p = nullptr;
  if (posix_memalign(&p, std::max(alignment, sizeof(void*)), size == 0 ? 1 : size) != 0) throw std::bad_alloc();
  return p;
}

std::string demangle(const char* symbol_line) {
  // "libfoo.so(_ZN3fooEv+0x1c) [0x7f..]" -> "foo()+0x1c (libfoo.so)"
  std::string line(symbol_line);
  const size_t open = line.find('('), plus = line.find('+', open), close = line.find(')', open);
  if (open == std::string::npos || close == std::string::npos) return line;
  const std::string object = line.substr(0, open);
  const size_t name_end = plus != std::string::npos && plus < close ? plus : close;
  const std::string mangled = line.substr(open + 1, name_end - open - 1);
  if (mangled.empty()) return line;
  int status = 0;
  char* name = abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status);
  std::string out = status == 0 && name ? name : mangled;
  std::free(name);
  if (out.size() > 150) out = out.substr(0, 147) + "...";
  const size_t slash = object.rfind('/');
  return out + "  [" + (slash == std::string::npos ? object : object.substr(slash + 1)) + "]";
}

}  // namespace

std::uint64_t allocationCount() { return g_allocations.load(std::memory_order_relaxed); }

void setAllocationTracing(bool on) {
  if (on) {
    void* warm[2];
    backtrace(warm, 2);  // the first call loads libgcc: allocate that now, not while tracing
  }
  g_tracing.store(on);
}

void printAllocationTraces(int frames_traced) {
  const bool was = g_tracing.exchange(false);
  std::sort(g_stacks, g_stacks + g_stack_count, [](const Stack& a, const Stack& b) { return a.count > b.count; });
  std::uint64_t total = 0;
  for (int i = 0; i < g_stack_count; ++i) total += g_stacks[i].count;
  std::fprintf(stderr, "allocation trace: %llu allocations over %d frames in %d distinct call stacks%s\n",
               static_cast<unsigned long long>(total), frames_traced, g_stack_count,
               g_stack_count == kMaxStacks ? " (table full: more not shown)" : "");
  for (int i = 0; i < g_stack_count; ++i) {
    const Stack& s = g_stacks[i];
    std::fprintf(stderr, "  %.2f per frame, %llu bytes in total:\n", static_cast<double>(s.count) / frames_traced,
                 static_cast<unsigned long long>(s.bytes));
    char** symbols = backtrace_symbols(const_cast<void**>(s.frames), s.depth);
    for (int k = 0; k < s.depth && symbols; ++k) std::fprintf(stderr, "      %s\n", demangle(symbols[k]).c_str());
    std::free(symbols);
  }
  g_stack_count = 0;
  g_tracing.store(was);
}

}  // namespace bench
}  // namespace beacon_landing

// Every replaceable allocation function, so that nothing escapes the count.
void* operator new(std::size_t size) { return beacon_landing::bench::allocate(size); }
void* operator new[](std::size_t size) { return beacon_landing::bench::allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return beacon_landing::bench::allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return beacon_landing::bench::allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) {
  return beacon_landing::bench::allocateAligned(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return beacon_landing::bench::allocateAligned(size, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
