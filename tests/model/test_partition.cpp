// Issue 5: the partition of a distributed run. The parts every rank assembles
// (BeamModel::set_partition) must add up to the serial residual, energy and tangent, with
// each element, element pair and coupling counted once, and the owned nodes must tile the
// numbering. Checked in one process for 1..4 "ranks" on models whose interactions and
// couplings cross the cut.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <random>
#include <string>
#include <vector>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"

namespace {

using namespace sectio;

struct Assembly {
  Eigen::VectorXd f;
  Eigen::SparseMatrix<double> k;
  double energy = 0;
};

Assembly assemble(const model::BeamModel& m, const model::NodalState& s) {
  Assembly a;
  std::vector<Eigen::Triplet<double>> t;
  model::MatrixInserter insert = [&](const std::vector<int>& dofs, const Eigen::MatrixXd& k) {
    for (std::size_t i = 0; i < dofs.size(); ++i)
      for (std::size_t j = 0; j < dofs.size(); ++j) t.emplace_back(dofs[i], dofs[j], k(i, j));
  };
  a.energy = m.assemble_internal(s, a.f, &insert);
  a.k.resize(m.num_dofs(), m.num_dofs());
  a.k.setFromTriplets(t.begin(), t.end());
  return a;
}

// A deformed state near the reference (so that interactions and couplings are loaded).
model::NodalState perturbed(const model::BeamModel& m, double size) {
  model::NodalState s = m.reference_state();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd dx(m.num_dofs());
  for (int i = 0; i < dx.size(); ++i) dx(i) = u(rng) * (i % 6 < 3 ? size : 0.05);
  model::BeamModel::update(s, dx);
  return s;
}

class Partition : public ::testing::TestWithParam<std::string> {};

TEST_P(Partition, RanksAddUpToTheSerialAssembly) {
  const model::ModelDefinition d =
      io::read_model_file(std::string(SECTIO_SOURCE_DIR) + "/examples/" + GetParam());
  model::BeamModel serial(d);
  const model::NodalState s = perturbed(serial, 1e-3 * serial.characteristic_length());
  const Assembly whole = assemble(serial, s);
  const double fscale = whole.f.lpNorm<Eigen::Infinity>();
  double kscale = 0;
  for (int c = 0; c < whole.k.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(whole.k, c); it; ++it)
      kscale = std::max(kscale, std::abs(it.value()));
  for (int size = 1; size <= 4; ++size) {
    Assembly sum;
    sum.f.setZero(serial.num_dofs());
    sum.k.resize(serial.num_dofs(), serial.num_dofs());
    int next_node = 0, elements = 0;
    for (int rank = 0; rank < size; ++rank) {
      model::BeamModel part(d);
      part.set_partition(rank, size);
      const auto [first, end] = part.owned_nodes();
      EXPECT_EQ(first, next_node) << "rank " << rank << " of " << size;
      EXPECT_GE(end, first);
      next_node = end;
      elements += part.partition_info().elements;
      const Assembly a = assemble(part, s);
      sum.f += a.f;
      sum.k += a.k;
      sum.energy += a.energy;
    }
    EXPECT_EQ(next_node, serial.num_nodes()) << size << " ranks";
    EXPECT_EQ(elements, static_cast<int>(serial.elements().size())) << size << " ranks";
    EXPECT_LE((sum.f - whole.f).lpNorm<Eigen::Infinity>(), 1e-12 * fscale) << size << " ranks";
    EXPECT_NEAR(sum.energy, whole.energy, 1e-12 * std::abs(whole.energy)) << size << " ranks";
    const Eigen::SparseMatrix<double> diff = sum.k - whole.k;
    double dmax = 0;
    for (int c = 0; c < diff.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(diff, c); it; ++it)
        dmax = std::max(dmax, std::abs(it.value()));
    EXPECT_LE(dmax, 1e-12 * kscale) << size << " ranks";
  }
}

TEST(Partition, RejectsABadRank) {
  const model::ModelDefinition d =
      io::read_model_file(std::string(SECTIO_SOURCE_DIR) + "/examples/elbow/elbow_lagrange.yaml");
  model::BeamModel m(d);
  EXPECT_THROW(m.set_partition(2, 2), std::invalid_argument);
  EXPECT_THROW(m.set_partition(0, 0), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Examples, Partition,
                         ::testing::Values("crosslinked_network/network.yaml",
                                           "elbow/elbow_lagrange.yaml",
                                           "crossed_fibers_debye/circle.yaml"),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.find('/'));
                           return n;
                         });

}  // namespace
