// Issue 5: `mpirun -np 2 sectio run` gives the serial result. Each case runs the example
// once serially (its own linear solver) and once on two ranks (partitioned assembly,
// PETSc's distributed solve), then compares every node's final position and rotation,
// the reactions and the Newton iteration counts. The cases cover what crosses the rank
// boundary: an SSIP between beams of different ranks (crossed fibres), a Lagrange coupling
// whose multiplier rows live on the last rank (elbow), and a cross-linked network with vdW
// (31 fibres, penalty couplings and element pairs across the cut).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

// Shell command of `sectio run` (serial, or under mpirun with `ranks` processes). Root
// (CI) needs Open MPI's explicit consent; oversubscription lets 2 ranks share fewer cores.
std::string run_command(const std::string& model, const std::string& out, int ranks) {
  std::string cmd;
  if (ranks > 1) {
    cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 "
          "mpirun --oversubscribe -np " +
          std::to_string(ranks) + " ";
  } else {
    cmd = "OMP_NUM_THREADS=1 ";
  }
  cmd += std::string(SECTIO_BINARY) + " run " + model + " --out " + out + " --quiet > " + out +
         ".log 2>&1";
  return cmd;
}

nlohmann::json run(const std::string& model, const std::string& out, int ranks) {
  fs::remove_all(out);
  const int rc = std::system(run_command(model, out, ranks).c_str());
  std::ifstream log(out + ".log");
  std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 0) << run_command(model, out, ranks) << "\n" << text;
  std::ifstream in(out + "/result.json");
  EXPECT_TRUE(in.good()) << out << "/result.json missing\n" << text;
  nlohmann::json j;
  if (in.good()) in >> j;
  return j;
}

// A copy of `model` with its one-line `solver:` block extended by `keys` (a flow mapping's
// inner text), e.g. to run the same example with a PETSc Krylov solver.
std::string with_solver(const std::string& model, const std::string& out, const std::string& keys) {
  std::ifstream in(model);
  std::ofstream o(out);
  std::string line;
  bool done = false;
  while (std::getline(in, line)) {
    if (line.rfind("solver: {", 0) == 0 && line.back() == '}') {
      line.pop_back();
      line += ", " + keys + "}";
      done = true;
    }
    o << line << "\n";
  }
  EXPECT_TRUE(done) << model << " has no one-line solver block";
  return out;
}

// Test name of an example path: its stem, non-alphanumerics as '_'.
std::string example_name(const ::testing::TestParamInfo<const char*>& info) {
  std::string n = fs::path(info.param).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

class DistributedRun : public ::testing::TestWithParam<const char*> {
 protected:
  std::string variant_;  // extra solver keys, empty = the example as it is
  void compare();
};

// A PETSc Krylov solve on both sides: GMRES + ILU(1) (RCM order) serially, GMRES + ASM with
// ILU(1) blocks on two ranks (what a distributed run turns ILU into), tolerance tight enough
// that Newton takes the same iterations. On the crossed fibres, whose SSIP couples the two
// ranks' beams. (Not on the penalty-coupled elbow or the cross-linked network: there the
// stiff links between the ranks' blocks leave ASM a poor preconditioner, GMRES breaks down
// or stalls and the steps are cut back, see docs/cluster.md, "Limits".)
class DistributedKrylovRun : public DistributedRun {
 protected:
  DistributedKrylovRun() {
    variant_ = "linear_solver: petsc, petsc: {ksp: gmres, pc: ilu, levels: 1, rtol: 1.0e-12}";
  }
};

TEST_P(DistributedKrylovRun, TwoRanksReproduceTheSerialRun) {
#ifndef SECTIO_HAVE_PETSC
  GTEST_SKIP() << "built without PETSc/MPI";
#endif
  compare();
}

TEST_P(DistributedRun, TwoRanksReproduceTheSerialRun) {
#ifndef SECTIO_HAVE_PETSC
  GTEST_SKIP() << "built without PETSc/MPI";
#endif
  compare();
}

void DistributedRun::compare() {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  std::string model = std::string(SECTIO_SOURCE_DIR) + "/examples/" + GetParam();
  const std::string stem = fs::path(model).stem().string() + (variant_.empty() ? "" : "-petsc");
  const std::string base =
      (fs::temp_directory_path() / ("sectio-mpi-" + std::to_string(getpid()) + "-" + stem))
          .string();
  if (!variant_.empty()) model = with_solver(model, base + ".yaml", variant_);
  const nlohmann::json serial = run(model, base + "-serial", 1);
  const nlohmann::json dist = run(model, base + "-mpi2", 2);
  ASSERT_FALSE(serial.is_null());
  ASSERT_FALSE(dist.is_null());
  EXPECT_EQ(serial["status"], "converged");
  EXPECT_EQ(dist["status"], "converged");
  ASSERT_EQ(serial["steps"].size(), dist["steps"].size());
  for (std::size_t s = 0; s < serial["steps"].size(); ++s)
    EXPECT_EQ(serial["steps"][s]["iterations"], dist["steps"][s]["iterations"]) << "step " << s;
  // Positions relative to the model size, rotations (quaternion components) absolute.
  double size = 0, dx = 0, dq = 0;
  const auto& bs = serial["final_state"];
  const auto& bd = dist["final_state"];
  ASSERT_EQ(bs.size(), bd.size());
  for (std::size_t b = 0; b < bs.size(); ++b) {
    const auto& ns = bs[b]["nodes"];
    const auto& nd = bd[b]["nodes"];
    ASSERT_EQ(ns.size(), nd.size());
    for (std::size_t n = 0; n < ns.size(); ++n) {
      for (int c = 0; c < 3; ++c) {
        size = std::max(size, std::abs(ns[n]["reference_position"][c].get<double>()));
        dx = std::max(dx, std::abs(ns[n]["position"][c].get<double>() -
                                   nd[n]["position"][c].get<double>()));
      }
      // q and -q are the same rotation: compare the closer sign.
      double plus = 0, minus = 0;
      for (int c = 0; c < 4; ++c) {
        const double a = ns[n]["quaternion"][c].get<double>(), d = nd[n]["quaternion"][c].get<double>();
        plus = std::max(plus, std::abs(a - d));
        minus = std::max(minus, std::abs(a + d));
      }
      dq = std::max(dq, std::min(plus, minus));
    }
  }
  std::cout << GetParam() << ": max |x_serial - x_mpi| = " << dx << " (model size " << size
            << "), quaternions " << dq << "\n";
  EXPECT_LT(dx, 1e-8 * size);
  EXPECT_LT(dq, 1e-8);
  // Reactions, relative to the largest.
  const auto& rs = serial["reactions"];
  const auto& rd = dist["reactions"];
  ASSERT_EQ(rs.size(), rd.size());
  double rmax = 0, dr = 0;
  for (std::size_t r = 0; r < rs.size(); ++r)
    for (const char* key : {"force", "moment"})
      for (int c = 0; c < 3; ++c) {
        rmax = std::max(rmax, std::abs(rs[r][key][c].get<double>()));
        dr = std::max(dr, std::abs(rs[r][key][c].get<double>() - rd[r][key][c].get<double>()));
      }
  std::cout << "  reactions: max difference " << dr << " of " << rmax << "\n";
  EXPECT_LE(dr, 1e-7 * rmax);
  fs::remove_all(base + "-serial");
  fs::remove_all(base + "-mpi2");
  fs::remove(base + "-serial.log");
  fs::remove(base + "-mpi2.log");
  if (!variant_.empty()) fs::remove(base + ".yaml");
}

INSTANTIATE_TEST_SUITE_P(Examples, DistributedRun,
                         ::testing::Values("crossed_fibers_debye/circle.yaml",
                                           "elbow/elbow_lagrange.yaml",
                                           "crosslinked_network/network.yaml"),
                         example_name);

INSTANTIATE_TEST_SUITE_P(Examples, DistributedKrylovRun,
                         ::testing::Values("crossed_fibers_debye/circle.yaml"),
                         example_name);

}  // namespace
