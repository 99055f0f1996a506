// BRHPO_CHECK: the project's check of its own invariants (docs/errors.md).
//
// For conditions that no input, file or caller can make false, only a bug in this code: a
// scratch buffer that was sized too small, two options that the code never sets together. A
// failed check prints "brhpo: internal error: <file>:<line>: <message> (a bug; please report
// it)" to stderr and aborts, so that it can never be caught and shown like a user's mistake.
// Checks stay on in Release builds; keep them out of per-element inner loops.
#pragma once

namespace brhpo::detail {

[[noreturn]] void InternalError(const char* file, int line, const char* message);

}  // namespace brhpo::detail

#define BRHPO_CHECK(condition, message)                              \
  do {                                                               \
    if (!(condition)) {                                              \
      ::brhpo::detail::InternalError(__FILE__, __LINE__, (message)); \
    }                                                                \
  } while (false)
