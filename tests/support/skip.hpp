#pragma once
// Catch2 2.x has no SKIP: print the marker that reachdb_add_tests gives CTest
// as SKIP_REGULAR_EXPRESSION (tests/CMakeLists.txt), so the test is reported
// as skipped, not passed, and leave the test case.
#include <catch2/catch.hpp>

#define REACHDB_SKIP(reason)                      \
    do {                                          \
        WARN("REACHDB_TEST_SKIPPED: " << reason); \
        return;                                   \
    } while (0)
