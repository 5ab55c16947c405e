// CELLPOTTS_ASSERT, the checks too hot to make always (a label's record read by ΔE, a site
// read by the sweep): built with CELLPOTTS_ASSERTIONS (this executable always is; the
// sanitizer and Debug builds are as a whole), a read outside the lattice aborts with a message.
#define CATCH_CONFIG_MAIN
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

#include "cellpotts/lattice/lattice.hpp"
#include "support/catch.hpp"

#ifndef CELLPOTTS_ASSERTIONS
#error "test_assertions.cpp must be built with CELLPOTTS_ASSERTIONS"
#endif

namespace cp = cellpotts;

namespace {
/// True when f() aborted (SIGABRT) in a forked child.
bool aborts(const std::function<void()>& f) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(2);  // the assertion's message is expected: keep the test log clean
    f();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT;
}
}  // namespace

TEST_CASE("assertions: a label or a site outside the lattice aborts", "[assertions]") {
  const cp::lattice<2> lat(cp::geometry<2>({10, 10}, {cp::boundary::bounded, cp::boundary::bounded}));
  CHECK(aborts([&] { (void)lat.volume(60000); }));
  CHECK(aborts([&] { (void)lat.stats(3); }));
  CHECK(aborts([&] { (void)lat.type_of(7); }));
  CHECK(aborts([&] { (void)lat[static_cast<cp::site_index>(lat.geo().storage_size())]; }));
  // and what is inside does not
  CHECK_FALSE(aborts([&] { (void)lat.volume(0); }));
  CHECK_FALSE(aborts([&] { (void)lat[lat.index({9, 9})]; }));
}
