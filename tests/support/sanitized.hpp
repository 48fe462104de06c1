// tests/support/sanitized.hpp: whether the test runs under AddressSanitizer (the sanitize build:
// clang, ASan + UBSan, -O1, docs/testing.md), where the statistical tests run fewer seeds and
// records: the same code paths at a fraction of the samples; the full sets are the release
// build's.
#pragma once

namespace dremlib::test {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#elif defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace dremlib::test
