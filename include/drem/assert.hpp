// drem/assert.hpp: DREM_ASSERT(cond), the check of a stated precondition (cond may hold commas).
//
// A piece built by a model from a configuration its validate() accepted (a filter constant l > 0,
// a stage's settings) states what it needs of its arguments and does not check it at run time:
// the model has. DREM_ASSERT checks it in debug builds, where a piece built by hand from bad
// arguments would otherwise compute with them: the program stops (std::abort, nothing printed, no
// exception, no heap). With NDEBUG (release builds, the embedded target) or DREM_NO_ASSERT defined
// before the first include, DREM_ASSERT(cond) is ((void)0) and cond is not evaluated.
#pragma once

#if !defined(NDEBUG) && !defined(DREM_NO_ASSERT)
#include <cstdlib>
#define DREM_ASSERT(...) ((__VA_ARGS__) ? static_cast<void>(0) : std::abort())
#else
#define DREM_ASSERT(...) ((void)0)
#endif
