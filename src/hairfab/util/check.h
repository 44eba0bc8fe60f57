// Internal invariant checks (pbrt-v4's check.h is the model).
//
// HAIRFAB_CHECK is always on and throws InternalError (never aborts: a batch
// job or the Python module must survive a bug in one input). HAIRFAB_DCHECK
// compiles away in release builds; use it on hot paths.
#pragma once

#include <string>

#include "hairfab/util/error.h"

#define HAIRFAB_STRINGIFY_(x) #x
#define HAIRFAB_STRINGIFY(x) HAIRFAB_STRINGIFY_(x)

#define HAIRFAB_CHECK(cond)                                                       \
  do {                                                                            \
    if (!(cond))                                                                  \
      throw ::hairfab::InternalError(std::string(__FILE__ ":" HAIRFAB_STRINGIFY( \
                                         __LINE__) ": check failed: ") +          \
                                     #cond);                                      \
  } while (0)

#define HAIRFAB_CHECK_MSG(cond, msg)                                              \
  do {                                                                            \
    if (!(cond))                                                                  \
      throw ::hairfab::InternalError(std::string(__FILE__ ":" HAIRFAB_STRINGIFY( \
                                         __LINE__) ": check failed: ") +          \
                                     #cond + ": " + (msg));                       \
  } while (0)

#ifdef NDEBUG
#define HAIRFAB_DCHECK(cond) \
  do {                       \
  } while (0)
#else
#define HAIRFAB_DCHECK(cond) HAIRFAB_CHECK(cond)
#endif
