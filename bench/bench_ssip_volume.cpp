// Cost at equal accuracy: the direct six-fold volume integral of Phi over two rigid straight
// fibers against the SSIP approach (paper introduction and section 4.3: a pre-computed
// section-section law pi(R21, Psi21), eq. 23, then only the two-fold integral along both
// axes, eq. 50).
//
//   bench_ssip_volume            Google Benchmark timings of the four methods
//   bench_ssip_volume --report   convergence scan against a high-order reference and, per
//                                method, the cheapest resolution reaching rel. err 1e-3 / 1e-5,
//                                timed; prints a Markdown table (used for BENCHMARKS.md)
//
// Fibers: cylinders of radius R = 1, length l = 10, homogeneous (rho = 1), vdW Phi = -x^-6
// (C6 = 1). Configurations: crossed at 90 degrees with centre distance 3R, parallel with axis
// distance 3R (both: surface gap R), crossed at 10R (far field, where the large-separation law
// is meant to work).
// Resolutions: a cross-section has the polar Gauss rule of order nc (nc radial x 2nc+2 angular
// points, section/cross_section.hpp), the length one Gauss-Legendre rule of ns points.
//   six-fold:      sum over (nc-rule x ns)^2 point pairs, inline kernel -1/s^3, s = |x|^2
//   SSIP quad:     sum over ns^2 section pairs of MolecularLaw (order nc) -- the SAME double sum
//                  reordered, so equal error at equal (nc, ns) and no asymptotic gain
//   SSIP table:    ns^2 section pairs of TabulatedLaw (B-spline over 4 invariants, built once)
//   SSIP closed:   ns^2 section pairs of DiskLargeSeparationLaw / DiskSmallGapVdwLaw
// Every SSIP evaluation includes relative_coordinates (Spurrier log), as in a beam code, and
// asks the law for its value only (Order::value); the six-fold sum is value only.
// BM_MolecularLaw{Reference,Kernel}, BM_SectionPairInline: issue 16.1, cost per molecule pair
// of one section pair (see BENCHMARKS.md "Issue 16.1").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "potential/disk_closed_form_law.hpp"
#include "potential/molecular_law.hpp"
#include "potential/section_pair.hpp"
#include "potential/tabulated_law.hpp"
#include "so3/so3.hpp"

using namespace sectio;
using namespace sectio::potential;

namespace {

constexpr double kRadius = 1.0, kLength = 10.0;

struct Fiber {
  Vec3 centre;
  Mat3 Lambda;  // e1 = axis
};
struct Config {
  const char* name;
  Fiber f1, f2;
};

Config make_config(int which) {
  const Mat3 I = Mat3::Identity();
  const Mat3 about_z = so3::exp<double>(Vec3(0, 0, std::numbers::pi / 2));  // e1 -> e_y
  switch (which) {
    case 0: return {"crossed 90 deg, centre distance 3R", {Vec3::Zero(), I}, {Vec3(0, 0, 3), about_z}};
    case 1: return {"parallel, axis distance 3R", {Vec3::Zero(), I}, {Vec3(0, 3, 0), I}};
    default: return {"crossed 90 deg, centre distance 10R", {Vec3::Zero(), I}, {Vec3(0, 0, 10), about_z}};
  }
}

const section::CrossSection& disk() {
  static const section::CrossSection s{section::circle(kRadius), {}};
  return s;
}
MoleculePotential vdw() { return MoleculePotential::power(-1.0, 6); }

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> w;
};

// Volume points of a fiber: section rule (in the e2, e3 plane) x Gauss along e1.
Cloud volume_cloud(const Fiber& f, int nc, int ns) {
  const section::Quadrature q = section::make_quadrature(disk(), nc);
  std::vector<double> t, wt;
  section::gauss_legendre(ns, t, wt);
  Cloud c;
  for (int i = 0; i < ns; ++i)
    for (std::size_t k = 0; k < q.size(); ++k) {
      const Vec3 xi(0.5 * kLength * t[i], q.points[k](0), q.points[k](1));
      c.x.push_back(f.centre + f.Lambda * xi);
      c.w.push_back(0.5 * kLength * wt[i] * q.weights[k] * q.densities[k]);
    }
  return c;
}

// The six-fold integral: every molecule pair once, Phi = -x^-6 inline (the cheapest honest
// implementation of the direct approach).
double sixfold(const Cloud& a, const Cloud& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    const Vec3 xa = a.x[i];
    double ei = 0;
    for (std::size_t j = 0; j < b.x.size(); ++j) {
      const double s = (b.x[j] - xa).squaredNorm();
      ei -= b.w[j] / (s * s * s);
    }
    e += a.w[i] * ei;
  }
  return e;
}

struct Stations {
  std::vector<Vec3> r1, r2;
  std::vector<double> w;  // Gauss weights times the Jacobian l/2
};
Stations stations(const Config& c, int ns) {
  std::vector<double> t, wt;
  section::gauss_legendre(ns, t, wt);
  Stations s;
  for (int i = 0; i < ns; ++i) {
    s.r1.push_back(c.f1.centre + c.f1.Lambda.col(0) * (0.5 * kLength * t[i]));
    s.r2.push_back(c.f2.centre + c.f2.Lambda.col(0) * (0.5 * kLength * t[i]));
    s.w.push_back(0.5 * kLength * wt[i]);
  }
  return s;
}

// The SSIP approach: two-fold Gauss along the axes of a section-section law (eq. 50).
double ssip_energy(const SsipLaw& law, const Config& c, const Stations& s) {
  double e = 0;
  const double cut = law.cutoff();
  for (std::size_t i = 0; i < s.r1.size(); ++i)
    for (std::size_t j = 0; j < s.r2.size(); ++j) {
      const RelativeCoordinates q = relative_coordinates(s.r1[i], c.f1.Lambda, s.r2[j], c.f2.Lambda);
      if (q.R21.norm() > cut) continue;
      e += s.w[i] * s.w[j] * law.evaluate(q.R21, q.Psi21, Order::value).pi;
    }
  return e;
}

// Seconds per call: the best of 3 batches of >= 50 ms each.
template <class F>
double seconds_per_call(F&& f) {
  using clock = std::chrono::steady_clock;
  double best = std::numeric_limits<double>::infinity();
  benchmark::DoNotOptimize(f());
  for (int rep = 0; rep < 3; ++rep) {
    long n = 0;
    const auto t0 = clock::now();
    double el = 0;
    do {
      benchmark::DoNotOptimize(f());
      ++n;
      el = std::chrono::duration<double>(clock::now() - t0).count();
    } while (el < 0.05);
    best = std::min(best, el / n);
  }
  return best;
}

TableOptions table_options(int level) {
  TableOptions o;
  o.order = 10;  // sample defect of the polar rule << fit error (tabulated_law.hpp)
  if (level == 0) { o.n_d = 16; o.n_a = o.n_b = o.n_w = 9; }
  if (level == 1) { o.n_d = 24; o.n_a = o.n_b = o.n_w = 13; }
  if (level == 2) { o.n_d = 32; o.n_a = o.n_b = o.n_w = 17; }
  return o;
}

std::string human(double s) {
  char b[64];
  if (s < 1e-3) std::snprintf(b, sizeof b, "%.1f us", s * 1e6);
  else if (s < 1) std::snprintf(b, sizeof b, "%.2f ms", s * 1e3);
  else std::snprintf(b, sizeof b, "%.2f s", s);
  return b;
}

// ---------------------------------------------------------------------------------------------
// --report

struct Found {
  bool ok = false;
  int nc = 0, ns = 0;
  double err = 0, seconds = 0;
  std::string note;
};

// Smallest ns with err <= tol for ns..ns+2 (guards against a sign change of the error).
int first_robust(const std::vector<double>& err, double tol, int ns0) {
  for (std::size_t i = 0; i + 2 < err.size(); ++i)
    if (err[i] <= tol && err[i + 1] <= tol && err[i + 2] <= tol) return ns0 + static_cast<int>(i);
  return -1;
}

void report() {
  const double tols[2] = {1e-3, 1e-5};
  const int NS0 = 2, NS1 = 48;
  std::printf("# bench_ssip_volume --report\n\n");
  std::printf("Cylinders R = %.0f, l = %.0f, rho = 1, Phi = -x^-6. Relative error against the "
              "six-fold reference; time = one energy evaluation (best of 3 batches).\n\n",
              kRadius, kLength);
  // Laws whose accuracy does not depend on nc (built once): scan ns, report the error floor.
    struct Candidate {
      std::string name;
      std::unique_ptr<SsipLaw> law;
      double build_s = 0;
    };
    std::vector<Candidate> laws;
    for (int level = 0; level < 3; ++level) {
      const TableOptions o = table_options(level);
      const auto t0 = std::chrono::steady_clock::now();
      auto tab = std::make_unique<TabulatedLaw>(TabulatedLaw::build(disk(), disk(), vdw(), o));
      const double bs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      char nm[96];
      std::snprintf(nm, sizeof nm, "SSIP table %dx%d^3", o.n_d, o.n_a);
      laws.push_back({nm, std::move(tab), bs});
    }
    laws.push_back({"SSIP closed form large_separation",
                    std::make_unique<DiskLargeSeparationLaw>(
                        DiskLargeSeparationLaw::from_sections(disk(), disk(), vdw(), 2)),
                    0});
    laws.push_back({"SSIP closed form small_gap",
                    std::make_unique<DiskSmallGapVdwLaw>(-1.0, 1.0, kRadius, 1.0, kRadius), 0});
  for (int which = 0; which < 3; ++which) {
    const Config c = make_config(which);
    // Reference: six-fold at (nc, ns) = (14, 56); (10, 44) gives its error estimate.
    const double ref = sixfold(volume_cloud(c.f1, 14, 56), volume_cloud(c.f2, 14, 56));
    const double ref2 = sixfold(volume_cloud(c.f1, 10, 44), volume_cloud(c.f2, 10, 44));
    std::printf("## %s\n\nreference Pi = %.12e (six-fold nc = 14, ns = 56; |Pi(10,44)/Pi - 1| = "
                "%.1e)\n\n",
                c.name, ref, std::abs(ref2 / ref - 1));
    std::printf("| method | tol | cheapest (nc, ns) | rel. error | time | six-fold / method |\n");
    std::printf("|---|---|---|---|---|---|\n");

    Found six[2], quad[2];
    // Six-fold and quadrature SSIP: scan nc, for each the smallest robust ns; the cheapest by
    // pair count (nc-rule size x ns)^2, timed afterwards.
    for (int nc = 1; nc <= 9; ++nc) {
      std::vector<double> err;
      for (int ns = NS0; ns <= NS1; ++ns)
        err.push_back(std::abs(sixfold(volume_cloud(c.f1, nc, ns), volume_cloud(c.f2, nc, ns)) / ref - 1));
      const double npts = nc * (2.0 * nc + 2);
      for (int t = 0; t < 2; ++t) {
        const int ns = first_robust(err, tols[t], NS0);
        if (ns < 0) continue;
        const double cost = std::pow(npts * ns, 2);
        const double best = six[t].ok ? std::pow(six[t].nc * (2.0 * six[t].nc + 2) * six[t].ns, 2) : 1e300;
        if (cost < best) six[t] = {true, nc, ns, err[ns - NS0], 0, ""};
      }
    }
    for (int t = 0; t < 2; ++t) {
      if (!six[t].ok) continue;
      const Cloud a = volume_cloud(c.f1, six[t].nc, six[t].ns), b = volume_cloud(c.f2, six[t].nc, six[t].ns);
      six[t].seconds = seconds_per_call([&] { return sixfold(a, b); });
      // Quadrature SSIP at the same (nc, ns): the same sum reordered.
      const MolecularLaw law(disk(), disk(), vdw(), six[t].nc);
      const Stations s = stations(c, six[t].ns);
      const double e = ssip_energy(law, c, s);
      quad[t] = {true, six[t].nc, six[t].ns, std::abs(e / ref - 1), 0, ""};
      quad[t].seconds = seconds_per_call([&] { return ssip_energy(law, c, s); });
    }
    auto row = [&](const char* m, double tol, const Found& f, double six_s) {
      if (!f.ok) {
        std::printf("| %s | %.0e | not reached%s | | | |\n", m, tol, f.note.c_str());
        return;
      }
      std::printf("| %s | %.0e | (%d, %d) | %.1e | %s | %.1f |\n", m, tol, f.nc, f.ns, f.err,
                  human(f.seconds).c_str(), six_s > 0 ? six_s / f.seconds : 0.0);
    };
    for (int t = 0; t < 2; ++t) {
      row("six-fold (inline Phi)", tols[t], six[t], six[t].seconds);
      row("SSIP quadrature law", tols[t], quad[t], six[t].seconds);
    }

    std::string floors;
    for (const Candidate& L : laws) {
      std::vector<double> err;
      for (int ns = NS0; ns <= NS1; ++ns)
        err.push_back(std::abs(ssip_energy(*L.law, c, stations(c, ns)) / ref - 1));
      const double floor_err = err.back();
      char fb[200];
      std::snprintf(fb, sizeof fb, "- %s: error at ns = %d: %.2e%s\n", L.name.c_str(), NS1,
                    floor_err,
                    L.build_s > 0 ? (", build " + human(L.build_s)).c_str() : "");
      floors += fb;
      for (int t = 0; t < 2; ++t) {
        Found f;
        const int ns = first_robust(err, tols[t], NS0);
        if (ns > 0) {
          const Stations s = stations(c, ns);
          f = {true, 0, ns, err[ns - NS0], 0, ""};
          f.seconds = seconds_per_call([&] { return ssip_energy(*L.law, c, s); });
        } else {
          char nb[64];
          std::snprintf(nb, sizeof nb, " (floor %.1e)", floor_err);
          f.note = nb;
        }
        std::string nm = L.name;
        if (f.ok) {
          std::printf("| %s | %.0e | (-, %d) | %.1e | %s | %.1f |\n", nm.c_str(), tols[t], f.ns,
                      f.err, human(f.seconds).c_str(),
                      six[t].ok ? six[t].seconds / f.seconds : 0.0);
        } else {
          row(nm.c_str(), tols[t], f, 0);
        }
      }
    }
    std::printf("\nError floors (ns = %d, i.e. law error alone):\n%s\n", NS1, floors.c_str());
    std::fflush(stdout);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Google Benchmark: one energy evaluation per method, args (config, nc, ns).

static void BM_SixFold(benchmark::State& st) {
  const Config c = make_config(static_cast<int>(st.range(0)));
  const int nc = static_cast<int>(st.range(1)), ns = static_cast<int>(st.range(2));
  const Cloud a = volume_cloud(c.f1, nc, ns), b = volume_cloud(c.f2, nc, ns);
  for (auto _ : st) benchmark::DoNotOptimize(sixfold(a, b));
  st.counters["pairs"] = static_cast<double>(a.x.size() * b.x.size());
  st.counters["per_pair"] = benchmark::Counter(
      static_cast<double>(a.x.size() * b.x.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SixFold)->Args({0, 3, 16})->Args({0, 5, 24})->Args({1, 3, 24})->Unit(benchmark::kMillisecond);

static void BM_SsipQuadrature(benchmark::State& st) {
  const Config c = make_config(static_cast<int>(st.range(0)));
  const MolecularLaw law(disk(), disk(), vdw(), static_cast<int>(st.range(1)));
  const Stations s = stations(c, static_cast<int>(st.range(2)));
  for (auto _ : st) benchmark::DoNotOptimize(ssip_energy(law, c, s));
}
BENCHMARK(BM_SsipQuadrature)->Args({0, 3, 16})->Args({0, 5, 24})->Args({1, 3, 24})->Unit(benchmark::kMillisecond);

static void BM_SsipTabulated(benchmark::State& st) {
  const Config c = make_config(static_cast<int>(st.range(0)));
  static const TabulatedLaw law = TabulatedLaw::build(disk(), disk(), vdw(), table_options(0));
  const Stations s = stations(c, static_cast<int>(st.range(1)));
  for (auto _ : st) benchmark::DoNotOptimize(ssip_energy(law, c, s));
}
BENCHMARK(BM_SsipTabulated)->Args({0, 16})->Args({1, 24})->Unit(benchmark::kMicrosecond);

static void BM_SsipClosedFormLargeSeparation(benchmark::State& st) {
  const Config c = make_config(static_cast<int>(st.range(0)));
  const auto law = DiskLargeSeparationLaw::from_sections(disk(), disk(), vdw(), 2);
  const Stations s = stations(c, static_cast<int>(st.range(1)));
  for (auto _ : st) benchmark::DoNotOptimize(ssip_energy(law, c, s));
}
BENCHMARK(BM_SsipClosedFormLargeSeparation)->Args({2, 12})->Args({0, 16})->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------
// Issue 16.1: one molecular law evaluation (one section pair) per iteration, per molecule
// pair, the previous implementation (evaluate_reference: per-point 3x3 products, AD rotation
// derivatives) against the kernel, at the three orders. Args (nc, order 0/1/2 = value,
// gradient, hessian). Section pair of the crossed configuration: R21 = (0.3, -0.2, 3),
// Psi21 = (0, 0, pi/2) + a small tilt, disks R = 1, vdW.
namespace {
const Vec3 kR21(0.3, -0.2, 3.0), kPsi21(0.05, -0.1, std::numbers::pi / 2);
void law_counters(benchmark::State& st, const MolecularLaw& law) {
  st.counters["per_pair"] = benchmark::Counter(
      static_cast<double>(law.pair_count()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  st.counters["pairs"] = static_cast<double>(law.pair_count());
}
}  // namespace

static void BM_MolecularLawReference(benchmark::State& st) {
  const MolecularLaw law(disk(), disk(), vdw(), static_cast<int>(st.range(0)));
  const bool hessian = st.range(1) == 2;
  for (auto _ : st) benchmark::DoNotOptimize(law.evaluate_reference(kR21, kPsi21, hessian));
  law_counters(st, law);
}
BENCHMARK(BM_MolecularLawReference)
    ->ArgsProduct({{2, 4, 8}, {1, 2}})
    ->Unit(benchmark::kMicrosecond);

static void BM_MolecularLawKernel(benchmark::State& st) {
  const MolecularLaw law(disk(), disk(), vdw(), static_cast<int>(st.range(0)));
  const Order order = st.range(1) == 0 ? Order::value
                      : st.range(1) == 1 ? Order::gradient
                                         : Order::hessian;
  for (auto _ : st) benchmark::DoNotOptimize(law.evaluate(kR21, kPsi21, order));
  law_counters(st, law);
}
BENCHMARK(BM_MolecularLawKernel)
    ->ArgsProduct({{2, 4, 8}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

// The same section pair's molecule pairs by the inline loop of the six-fold sum (value only).
static void BM_SectionPairInline(benchmark::State& st) {
  const int nc = static_cast<int>(st.range(0));
  const section::Quadrature q = section::make_quadrature(disk(), nc);
  Cloud a, b;
  const Mat3 L2 = so3::exp<double>(kPsi21);
  for (std::size_t k = 0; k < q.size(); ++k) {
    const Vec3 xi(0.0, q.points[k](0), q.points[k](1));
    a.x.push_back(xi);
    a.w.push_back(q.weights[k] * q.densities[k]);
    b.x.push_back(kR21 + L2 * xi);
    b.w.push_back(q.weights[k] * q.densities[k]);
  }
  for (auto _ : st) benchmark::DoNotOptimize(sixfold(a, b));
  st.counters["per_pair"] = benchmark::Counter(
      static_cast<double>(a.x.size() * b.x.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SectionPairInline)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--report") == 0) {
      report();
      return 0;
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
