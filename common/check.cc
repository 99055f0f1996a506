#include "common/check.h"

#include <cstdio>
#include <cstdlib>

namespace brhpo::detail {

void InternalError(const char* file, int line, const char* message) {
  std::fprintf(stderr, "brhpo: internal error: %s:%d: %s (a bug; please report it)\n", file, line,
               message);
  std::fflush(stderr);
  std::abort();
}

}  // namespace brhpo::detail
