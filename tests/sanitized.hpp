// Whether this test binary is built with AddressSanitizer. The long statistical tests of the
// pure cores run fewer cases there: the sanitized suite looks for memory errors (a few cases
// walk the same code), the Release suite runs every case for the statistics.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define ECHELON_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ECHELON_TEST_ASAN 1
#endif
#endif

namespace echelon::test {
#ifdef ECHELON_TEST_ASAN
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
}  // namespace echelon::test
