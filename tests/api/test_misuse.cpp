// The C++ API misused as a modeller might (docs/reliability.md, "The C++ API misused"): each
// case runs in a forked child (a crash or an endless allocation before the fix must fail the
// case, not the suite) and must end in a clear error — std::invalid_argument or
// std::length_error whose message names the parameter — or in the documented outcome.
// Written against the API as it was before these checks, so that it builds on the old
// headers too: built there, the cases fail (docs/reliability.md gives the count).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "cellpotts/hamiltonian/activity_constraint.hpp"
#include "cellpotts/hamiltonian/chemotaxis.hpp"
#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/persistence_constraint.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/initializers.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"
#include "cellpotts/pde/field.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;

namespace {

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

/// What a child that ran `f` reported: "error: <message>" for an exception of the library's
/// kinds, "ok" for a normal return, "crash: signal N" or "exit N" otherwise.
std::string in_child(const std::function<void()>& f, rlim_t memory_limit = rlim_t{4} << 30) {
  int pipe_fd[2];
  REQUIRE(::pipe(pipe_fd) == 0);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(pipe_fd[0]);
    for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);  // not Catch2's handlers
#ifndef __SANITIZE_ADDRESS__  // ASan's shadow memory lies far beyond any such limit
    const rlimit lim{memory_limit, memory_limit};
    ::setrlimit(RLIMIT_AS, &lim);
#else
    (void)memory_limit;
#endif
    std::string out;
    try {
      f();
      out = "ok";
    } catch (const std::invalid_argument& e) {
      out = std::string("error: ") + e.what();
    } catch (const std::length_error& e) {
      out = std::string("error: ") + e.what();
    } catch (const std::out_of_range& e) {
      out = std::string("error: ") + e.what();
    } catch (const std::exception& e) {
      out = std::string("other exception: ") + e.what();
    }
    [[maybe_unused]] auto n = ::write(pipe_fd[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(pipe_fd[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = ::read(pipe_fd[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(pipe_fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return "crash: signal " + std::to_string(WTERMSIG(status));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "exit " + std::to_string(WEXITSTATUS(status));
  return out;
}

/// The child ended in a library error whose message holds every one of `words`.
void require_error(const std::function<void()>& f, std::initializer_list<const char*> words) {
  const std::string r = in_child(f);
  INFO(r);
  // CHECK, not REQUIRE: every misuse of a test case is tried and counted.
  CHECK(r.rfind("error: ", 0) == 0);
  if (r.rfind("error: ", 0) != 0) return;
  for (const char* w : words) CHECK(r.find(w) != std::string::npos);
}

using lattice2 = cp::lattice<2>;
using lattice3 = cp::lattice<3>;
const cp::geometry<2> bounded_2d({12, 12}, {cp::boundary::bounded, cp::boundary::bounded});
const cp::geometry<3> periodic_3d({8, 8, 8}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::periodic});

/// Two cells of type A on a 12×12 lattice (and a B type), for the terms to be assembled on.
struct tissue {
  lattice2 lat{bounded_2d};
  cp::type_id a = lat.add_type("A"), b = lat.add_type("B");
  std::uint16_t c1 = lat.add_compartment(lat.new_cell(), a), c2 = lat.add_compartment(lat.new_cell(), b);
  tissue() {
    for (int x = 2; x < 6; ++x)
      for (int y = 2; y < 6; ++y) lat.set_label(lat.index({x, y}), c1), lat.set_label(lat.index({x + 5, y + 5}), c2);
  }
};

/// Assembles a sweep of `term` alone on `lat` and runs one MCS: where a term that does not
/// fit the lattice must be refused.
template <class Term, class Lattice>
void sweep_once(Lattice& lat, Term term) {
  cp::hamiltonian<Term> h(std::move(term));
  cp::metropolis<Lattice, decltype(h)> mc(lat, h, 10.0);
  cp::rng g(1);
  mc.sweep(g);
}

/// A term whose ΔE is NaN (a bug in a user's term): every live copy is evaluated.
struct nan_term {
  template <class Lattice>
  double delta(const Lattice&, const cp::copy_attempt<typename Lattice::label_type>&) const noexcept { return NaN; }
};

}  // namespace

// ----- parameters that are not numbers, or out of range --------------------------------
TEST_CASE("misuse: volume constraint with a NaN or infinite lambda, or a NaN or negative target", "[misuse]") {
  require_error([] { cp::volume_constraint v; v.set(2, NaN, 16); }, {"volume_constraint", "lambda", "nan"});
  require_error([] { cp::volume_constraint v; v.set(2, inf, 16); }, {"volume_constraint", "lambda", "inf"});
  require_error([] { cp::volume_constraint v; v.set(2, 1, NaN); }, {"volume_constraint", "target", "nan"});
  require_error([] { cp::volume_constraint v; v.set(2, 1, -5); }, {"volume_constraint", "target", "-5"});
  require_error([] { cp::volume_constraint v; v.set(2, 1, 16); v.set_target(2, NaN); }, {"volume_constraint", "target"});
}

TEST_CASE("misuse: surface constraint with a NaN target", "[misuse]") {
  require_error([] { tissue t; cp::surface_constraint<2> s(t.lat); s.set(t.c1, 1, NaN); }, {"surface_constraint", "target"});
  require_error([] { tissue t; cp::surface_constraint<2> s(t.lat); s.set(t.c1, 1, 16); s.set_target(t.c1, -1); }, {"surface_constraint", "target"});
}

TEST_CASE("misuse: a NaN or infinite J", "[misuse]") {
  require_error([] { tissue t; cp::interface_energy<2, 2> j(t.lat.geo(), t.lat.type_count()); j.set_external(t.a, cp::medium_type, NaN); },
                {"interface_energy", "J", "nan"});
  require_error([] { tissue t; cp::interface_energy<2, 2> j(t.lat.geo(), t.lat.type_count()); j.set_internal(t.a, t.b, -inf); },
                {"interface_energy", "J", "-inf"});
}

TEST_CASE("misuse: a NaN or zero temperature", "[misuse]") {
  for (double temperature : {NaN, 0.0, -1.0, inf})
    require_error([&] {
      tissue t;
      cp::hamiltonian<cp::volume_constraint> h;
      cp::metropolis<lattice2, decltype(h)> mc(t.lat, h, temperature);
    }, {"metropolis", "temperature"});
}

TEST_CASE("misuse: a term whose delta is NaN: the copy is rejected, never accepted", "[misuse]") {
  const std::string r = in_child([] {
    tissue t;
    cp::hamiltonian<nan_term> h;
    cp::metropolis<lattice2, decltype(h), cp::uniform_sampler> mc(t.lat, h, 10.0);
    cp::rng g(3);
    std::uint64_t accepted = 0, evaluated = 0;
    for (int k = 0; k < 20; ++k) {
      const auto c = mc.sweep(g);
      accepted += c.accepted, evaluated += c.evaluated;
    }
    if (evaluated == 0 || accepted != 0) throw std::invalid_argument("accepted " + std::to_string(accepted) + " of " + std::to_string(evaluated));
  });
  REQUIRE(r == "ok");
}

TEST_CASE("misuse: chemotaxis with a NaN lambda or saturation, or towards an unknown type", "[misuse]") {
  require_error([] {
    tissue t;
    cp::scalar_field<2> f(t.lat.geo());
    cp::chemotaxis<cp::scalar_field<2>> c(f, t.lat.type_count());
    c.set(t.a, {NaN, cp::chemotaxis_formula::simple, 0.0, {}});
  }, {"chemotaxis", "lambda", "nan"});
  require_error([] {
    tissue t;
    cp::scalar_field<2> f(t.lat.geo());
    cp::chemotaxis<cp::scalar_field<2>> c(f, t.lat.type_count());
    c.set(t.a, {10, cp::chemotaxis_formula::saturation, NaN, {}});
  }, {"chemotaxis", "saturation"});
  require_error([] {
    tissue t;
    cp::scalar_field<2> f(t.lat.geo());
    cp::chemotaxis<cp::scalar_field<2>> c(f, t.lat.type_count());
    c.set(t.a, {10, cp::chemotaxis_formula::simple, 0.0, {cp::type_id{40}}});
  }, {"chemotaxis", "towards"});
}

TEST_CASE("misuse: activity and persistence with values that are not numbers", "[misuse]") {
  require_error([] { tissue t; cp::activity_constraint<2> a(t.lat); a.set(t.a, inf, 20); }, {"activity_constraint", "lambda", "inf"});
  require_error([] { tissue t; cp::activity_constraint<2> a(t.lat); a.set(t.a, 200, NaN); }, {"activity_constraint", "max_act"});
  require_error([] { tissue t; cp::persistence_constraint<2> p(t.lat, 1); p.set(t.a, {10, NaN, 10}); }, {"persistence_constraint", "persist"});
}

// ----- tables that do not fit the lattice -------------------------------------------------
TEST_CASE("misuse: a J table for fewer types than the lattice has", "[misuse]") {
  require_error([] {
    tissue t;
    cp::interface_energy<2, 2> j(t.lat.geo(), 2);  // medium and outside only: A and B missing
    sweep_once(t.lat, j);
  }, {"interface_energy", "type_count", "4 types"});
}

TEST_CASE("misuse: a type added to the lattice after the J table was built", "[misuse]") {
  require_error([] {
    tissue t;
    cp::interface_energy<2, 2> j(t.lat.geo(), t.lat.type_count());
    cp::hamiltonian<cp::interface_energy<2, 2>> h(j);
    cp::metropolis<lattice2, decltype(h)> mc(t.lat, h, 10.0);
    cp::rng g(1);
    mc.sweep(g);  // fits: the lattice has 4 types
    const cp::type_id late = t.lat.add_type("late");
    const auto l = t.lat.add_compartment(t.lat.new_cell(), late);
    t.lat.set_label(t.lat.index({10, 1}), l);
    for (int k = 0; k < 5; ++k) mc.sweep(g);
  }, {"interface_energy", "type_count"});
}

TEST_CASE("misuse: a J table or a surface term built for another geometry", "[misuse]") {
  require_error([] {
    tissue t;
    const cp::geometry<2> other({20, 12}, {cp::boundary::bounded, cp::boundary::bounded});
    cp::interface_energy<2, 2> j(other, t.lat.type_count());
    sweep_once(t.lat, j);
  }, {"interface_energy", "geometry", "20x12"});
  require_error([] {
    tissue t;
    lattice2 other(cp::geometry<2>({20, 12}, {cp::boundary::bounded, cp::boundary::bounded}));
    cp::surface_constraint<2> s(other);
    sweep_once(t.lat, s);
  }, {"surface_constraint", "geometry"});
  require_error([] {
    tissue t;
    lattice2 other(cp::geometry<2>({20, 12}, {cp::boundary::bounded, cp::boundary::bounded}));
    cp::connectivity_constraint<2> s(other);
    sweep_once(t.lat, s);
  }, {"connectivity_constraint", "geometry"});
}

TEST_CASE("misuse: activity or chemotaxis built before the lattice's last type", "[misuse]") {
  require_error([] {
    lattice2 lat(bounded_2d);
    const auto a = lat.add_type("A");
    cp::activity_constraint<2> act(lat);
    const auto late = lat.add_type("late");
    lat.set_label(lat.index({3, 3}), lat.add_compartment(lat.new_cell(), late));
    lat.set_label(lat.index({6, 6}), lat.add_compartment(lat.new_cell(), a));
    sweep_once(lat, act);
  }, {"activity_constraint", "type_count"});
  require_error([] {
    lattice2 lat(bounded_2d);
    cp::scalar_field<2> f(lat.geo());
    cp::chemotaxis<cp::scalar_field<2>> c(f, lat.type_count());
    const auto late = lat.add_type("late");
    lat.set_label(lat.index({3, 3}), lat.add_compartment(lat.new_cell(), late));
    sweep_once(lat, c);
  }, {"chemotaxis", "type_count"});
}

TEST_CASE("misuse: a volume constraint on a label the lattice does not have", "[misuse]") {
  require_error([] {
    tissue t;
    cp::volume_constraint v;
    v.set(60000, 1, 16);
    sweep_once(t.lat, v);
  }, {"volume_constraint", "label", "60000"});
  require_error([] {  // and its total, which read the lattice's volumes beyond its labels
    tissue t;
    cp::volume_constraint v;
    v.set(60000, 1, 16);
    (void)v.total(t.lat);
  }, {"volume_constraint", "label", "60000"});
}

// ----- sites and sizes --------------------------------------------------------------------
TEST_CASE("misuse: set_label, convert or assign on a site outside the lattice", "[misuse]") {
  require_error([] { tissue t; t.lat.set_label(static_cast<cp::site_index>(t.lat.geo().storage_size() + 100), t.c1); },
                {"set_label", "not a real site"});
  require_error([] { tissue t; t.lat.set_label(t.lat.index({-1, 3}), t.c1); }, {"set_label", "not a real site"});  // the halo
  require_error([] { tissue t; t.lat.convert(4000000000u, t.c1); }, {"convert", "not a real site"});
  require_error([] { tissue t; t.lat.assign(t.lat.index({3, 12}), t.c1, {}); }, {"assign", "not a real site"});
  // A periodic halo site is a copy of a real one: painting it would break the mirror.
  require_error([] {
    lattice3 lat(periodic_3d);
    const auto a = lat.add_type("A");
    lat.set_label(lat.index({-1, 0, 0}), lat.add_compartment(lat.new_cell(), a));
  }, {"set_label", "not a real site"});
}

TEST_CASE("misuse: extents whose product wraps around, and a lattice too large for memory", "[misuse]") {
  require_error([] { cp::geometry<3> g({4194300, 4194300, 4194300}, {cp::boundary::bounded, cp::boundary::bounded, cp::boundary::bounded}); },
                {"lattice too large", "4194300x4194300x4194300"});
  require_error([] { cp::geometry<3> g({2000, 2000, 2000}, {cp::boundary::bounded, cp::boundary::bounded, cp::boundary::bounded}); },
                {"lattice too large", "2000x2000x2000"});
  require_error([] { cp::geometry<2> g({0, 10}, {cp::boundary::bounded, cp::boundary::bounded}); }, {"extent[0]", "0"});
  // 1200³ fits the 32-bit index but not a child held to 4 GiB: the message says how much it needs.
  // (Not under ASan, whose allocator aborts where the standard one throws std::bad_alloc.)
#ifndef __SANITIZE_ADDRESS__
  require_error([] { lattice3 lat(cp::geometry<3>({1200, 1200, 1200}, {cp::boundary::bounded, cp::boundary::bounded, cp::boundary::bounded})); },
                {"1200x1200x1200", "MiB", "available"});
#endif
}

TEST_CASE("misuse: a periodic axis shorter than the halo needs", "[misuse]") {
  require_error([] { cp::geometry<2> g({4, 10}, {cp::boundary::periodic, cp::boundary::bounded}); }, {"extent[0]", "4", ">= 5"});
  REQUIRE(in_child([] { lattice2 lat(cp::geometry<2>({5, 10}, {cp::boundary::periodic, cp::boundary::bounded})); }) == "ok");
}

// ----- the PDE ----------------------------------------------------------------------------
TEST_CASE("misuse: a diffusion constant too large to substep, a zero or unstable bound, NaN secretion", "[misuse]") {
  require_error([] { lattice3 lat(periodic_3d); cp::diffusion_solver<3> s(lat.geo(), {1e9, 0.0, {}}); }, {"diffusion_solver", "diffusion", "1e+09"});
  require_error([] { lattice3 lat(periodic_3d); cp::diffusion_solver<3> s(lat.geo(), {NaN, 0.0, {}}); }, {"diffusion_solver", "diffusion"});
  require_error([] {
    lattice3 lat(periodic_3d);
    cp::diffusion_parameters p{0.1, 0.0, {}};
    p.max_stable_diffusion = 0.0;
    cp::diffusion_solver<3> s(lat.geo(), p);
  }, {"diffusion_solver", "max_stable_diffusion", "0"});
  require_error([] {
    lattice3 lat(periodic_3d);
    cp::diffusion_parameters p{0.1, 0.0, {}};
    p.max_stable_diffusion = 0.2;  // above 1/6, the explicit 3D scheme's limit
    cp::diffusion_solver<3> s(lat.geo(), p);
  }, {"diffusion_solver", "max_stable_diffusion", "0.2"});
  require_error([] {
    lattice3 lat(periodic_3d);
    const auto a = lat.add_type("A");
    cp::diffusion_solver<3> s(lat.geo(), {0.1, 0.0, {{a, NaN, std::nullopt}}});
  }, {"diffusion_solver", "secretion rate", "nan"});
}

TEST_CASE("the PDE's stability bound is CompuCell3D's per dimension: 0.23 in 2D, 0.14 in 3D", "[misuse]") {
  // DiffusionSolverFE on a square lattice: maxStableDiffConstant 0.23 (2D) and 0.14 (3D);
  // n = ceil(D / bound) substeps.
  const lattice2 lat2(bounded_2d);
  const lattice3 lat3(periodic_3d);
  for (const auto& [d, n2, n3] : {std::tuple{0.1, 1, 1}, {0.2, 1, 2}, {0.23, 1, 2}, {0.5, 3, 4}, {1.0, 5, 8}}) {
    CAPTURE(d);
    CHECK(cp::diffusion_solver<2>(lat2.geo(), {d, 0.0, {}}).substeps() == n2);
    CHECK(cp::diffusion_solver<3>(lat3.geo(), {d, 0.0, {}}).substeps() == n3);
  }
  // The explicit scheme's limit, 1/(2·Dim), is the largest bound a user may set.
  require_error([] {
    lattice2 lat(bounded_2d);
    cp::diffusion_parameters p{0.1, 0.0, {}};
    p.max_stable_diffusion = 0.26;
    cp::diffusion_solver<2> s(lat.geo(), p);
  }, {"max_stable_diffusion", "0.25"});
}

// ----- initialisers -------------------------------------------------------------------------
TEST_CASE("misuse: a blob with a NaN radius, a centre off the lattice, or no cell inside", "[misuse]") {
  const auto blob = [](double radius, std::vector<double> centre) {
    return [=] {
      lattice2 lat(cp::geometry<2>({40, 40}, {cp::boundary::bounded, cp::boundary::bounded}));
      const auto a = lat.add_type("A");
      cp::rng g(1);
      cp::model::blob_layout b;
      b.radius = radius;
      b.types = {a};
      b.centre = centre;
      cp::model::blob_initializer(lat, b, g);
    };
  };
  require_error(blob(NaN, {}), {"blob_initializer", "radius", "nan"});
  require_error(blob(10, {80, 20}), {"blob_initializer", "centre[0]", "80"});
  require_error(blob(10, {20, -3}), {"blob_initializer", "centre[1]", "-3"});
  require_error(blob(0.5, {2.5, 2.5}), {"blob_initializer", "radius"});
  REQUIRE(in_child(blob(10, {20, 20})) == "ok");
}
