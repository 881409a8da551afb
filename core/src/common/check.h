#pragma once
// Debug assertions for core's internal invariants (never for user input, which gets a Status).
// Active when NDEBUG is not defined: Debug builds and the sanitizer builds (CMakeLists.txt).

#include <cassert>

/// Asserts an internal invariant; `why` says what it means when it fails.
#define GEODESIC_DCHECK(condition, why) assert((condition) && (why))
