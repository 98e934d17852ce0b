#pragma once
/// @file BEYOND_TSAN: defined when compiling under ThreadSanitizer (`make tsan`), where a few
/// places trade the threads of uninstrumented libraries for threads TSan can see
/// (core/parallel.hpp, render's Embree device).
#if defined(__SANITIZE_THREAD__)
#define BEYOND_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define BEYOND_TSAN 1
#endif
#endif
