#include "core/result.hpp"

#include <catch2/catch.hpp>
#include <memory>
#include <string>

using namespace reachdb;

namespace {
// Counts copies, so a test can see that the macros move or bind, never copy.
struct Counted {
    static inline int copies = 0;
    int value = 0;
    explicit Counted(int v) : value(v) {}
    Counted(const Counted& o) : value(o.value) { ++copies; }
    Counted(Counted&&) noexcept = default;
    Counted& operator=(const Counted& o) {
        value = o.value;
        ++copies;
        return *this;
    }
    Counted& operator=(Counted&&) noexcept = default;
};

Result<Counted> make(bool ok, ErrorKind kind) {
    if (!ok) return Error{"made to fail", kind};
    return Counted(7);
}

Status try_named(bool ok, ErrorKind kind, int& seen) {
    const Result<Counted> r = make(ok, kind);
    REACHDB_TRY(r);  // a named Result: bound by reference
    seen = r->value;
    return {};
}

Result<int> assign(bool ok, ErrorKind kind) {
    REACHDB_ASSIGN_OR_RETURN(auto c, make(ok, kind));
    return c.value + 1;
}

Result<int> assign_move_only(bool ok) {
    auto make_ptr = [&]() -> Result<std::unique_ptr<int>> {
        if (!ok) return busy_error("held by another writer");
        return std::make_unique<int>(3);
    };
    REACHDB_ASSIGN_OR_RETURN(std::unique_ptr<int> p, make_ptr());
    return *p;
}
}  // namespace

TEST_CASE("an error's kind survives REACHDB_TRY and REACHDB_ASSIGN_OR_RETURN", "[core][result]") {
    for (ErrorKind kind : {ErrorKind::kInvalidInput, ErrorKind::kIo, ErrorKind::kCorrupt,
                           ErrorKind::kBusy, ErrorKind::kUnsupported}) {
        INFO(error_kind_name(kind));
        int seen = 0;
        const Status s = try_named(false, kind, seen);
        REQUIRE_FALSE(s.ok());
        CHECK(s.error().kind == kind);
        CHECK(s.error().message == "made to fail");
        const Result<int> r = assign(false, kind);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().kind == kind);
        CHECK(r.error().message == "made to fail");
    }
    const Result<int> busy = assign_move_only(false);
    REQUIRE_FALSE(busy.ok());
    CHECK(busy.error().kind == ErrorKind::kBusy);
}

TEST_CASE("the macros pass values on without copying them", "[core][result]") {
    Counted::copies = 0;
    int seen = 0;
    REQUIRE(try_named(true, ErrorKind::kIo, seen).ok());
    CHECK(seen == 7);
    const Result<int> r = assign(true, ErrorKind::kIo);
    REQUIRE(r.ok());
    CHECK(*r == 8);
    CHECK(Counted::copies == 0);
    const Result<int> p = assign_move_only(true);  // compiles only if moved
    REQUIRE(p.ok());
    CHECK(*p == 3);
}

TEST_CASE("the error helpers set their kinds", "[core][result]") {
    CHECK(Error{"x"}.kind == ErrorKind::kInvalidInput);
    CHECK(io_error("x").kind == ErrorKind::kIo);
    CHECK(corrupt_error("x").kind == ErrorKind::kCorrupt);
    CHECK(busy_error("x").kind == ErrorKind::kBusy);
    CHECK(unsupported_error("x").kind == ErrorKind::kUnsupported);
}
