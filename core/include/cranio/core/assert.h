// Invariant checks that stay on in every build type, tests included.
// A failed check is a bug in cranio, never a user error: user errors throw
// InputError instead.
#pragma once

namespace cranio::detail {
[[noreturn]] void assertion_failed(const char* expr, const char* file, int line, const char* message);
}

#define CRANIO_ASSERT(cond, message)                                                     \
  do {                                                                                   \
    if (!(cond)) ::cranio::detail::assertion_failed(#cond, __FILE__, __LINE__, message); \
  } while (false)
