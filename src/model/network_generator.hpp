#pragma once
// Random fibre networks and bundles built reproducibly from a seed (issue 5): N straight
// fibres of one length and radius in a box [0, Lx] x [0, Ly] x [0, Lz], random (isotropic
// 3D), planar (in xy) or aligned (along x, optional angular spread) orientations, optionally
// grouped in parallel bundles; six-dof penalty cross-links where two fibres come closer than
// d_link; a van der Waals SSIP between all fibres; grips at x = 0 (clamped) and x = Lx
// (moved: tension or shear). The same parameters and seed give the same model, bit for bit,
// on every machine (splitmix64, plain double arithmetic, no library random distributions).
// Every neighbour query (non-overlap placement, crossing detection) goes through a uniform
// grid, so generation is O(N) at fixed fibre density. Options and the model file it writes:
// docs/generate.md.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model_definition.hpp"

namespace sectio::model {

struct NetworkParameters {
  int fibres = 100;          // fibres placed (before trimming and dropping)
  std::uint64_t seed = 1;
  Eigen::Vector3d box{1.0, 1.0, 0.1};  // [Lx, Ly, Lz]; fibres are clipped to it
  double fibre_length = 0.6;
  double radius = 0.005;
  int elements = 6;          // elements of a full-length fibre (shorter ones: in proportion)
  int order = 2;             // Lagrange order, 1..4
  double youngs_modulus = 1.0e4, poisson_ratio = 0.3;

  enum class Orientation { Random, Planar, Aligned } orientation = Orientation::Planar;
  double spread_deg = 0;     // Aligned: directions uniform on the cap within this angle of x

  int bundle_size = 1;       // fibres per bundle (1: single fibres)
  double bundle_spacing = 0; // centre distance of neighbouring fibres in a bundle; 0: d_min

  double d_min = 0;          // smallest centreline distance between fibres; 0: 3 radius
  double d_link = 0;         // cross-link where two fibres are closer; 0: 6 radius
  double min_length = 0;     // clipped fibres shorter than this are drawn again; 0: length/3
  double min_span = 0;       // trimmed fibres shorter than this are dropped; 0: length/12
  double eps_r = 0;          // cross-link penalty (translational); 0: 6 EA / element length
  double eps_psi = 0;        // rotational; 0: 20 EI / element length
  bool trim = true;          // trim dangling ends to the outermost anchors (links, grips)
  int max_draws = 0;         // placement attempts in all; 0: 200 N + 1000

  // Van der Waals between all fibres: molecule law k x^-6 (density 1), optional steric
  // k_steric x^-12, as the SSIP `vdw_law`.
  enum class VdwLaw { None, Quadrature, LargeSeparation, SmallGap } vdw_law = VdwLaw::Quadrature;
  std::optional<double> vdw_k;  // default: -5e-8 (E / 1e4) (radius / 0.005)^4 (the
                                // crosslinked example's law, scaled with EI)
  double steric_k = 0;          // 0: none (quadrature and small_gap only)
  double x_reg = 0;             // quadrature: regularization of Phi below it; 0: radius / 2
  int resolution = 2;           // quadrature: cross-section order
  double g_reg = 0;             // small_gap: regularization gap; 0: radius / 4
  double cutoff = 0;            // centroid distance; 0: 12 radius
  int points = 5, segments = 1; // interaction integration per element

  enum class Test { Tension, Shear } test = Test::Tension;
  int shear_direction = 1;   // Shear: 1 = uy, 2 = uz at the grips
  double strain = 0.1;       // prescribed displacement = strain * Lx
  int load_steps = 10;
  int max_iterations = 30;
  double residual_tolerance = 1e-8;
  std::string linear_solver;  // written into solver.linear_solver only if non-empty
  bool vtu = true;            // output.vtu

  std::string title;          // empty: generated from the parameters
};

// What came out: counts at each stage, sizes of the finite element model.
struct NetworkSummary {
  int drawn = 0;             // placement attempts (bundles)
  int placed = 0;            // fibres placed in the box
  int trimmed = 0;           // fibres shortened by trimming
  int dropped_short = 0;     // dropped by trimming (fewer than two anchors, span < min_span)
  int dropped_unconnected = 0;  // not in a component that links both grips
  int fibres = 0;            // kept
  int clamped = 0, gripped = 0;
  int cross_links = 0;
  int elements = 0, nodes = 0, dofs = 0;
  double seconds = 0;        // generation time (wall clock)
};

// A parameter out of range: what() is "KEY: message", KEY the option name (as on the
// command line without the dashes, e.g. "radius: expected a positive number, got -1").
class NetworkParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Defaults filled in (d_min, d_link, eps, law constants...) and checked. Throws
// NetworkParameterError.
NetworkParameters resolved(const NetworkParameters& p);

// Builds the network model. Throws NetworkParameterError for bad parameters and
// std::runtime_error when the fibres cannot be placed or no connected path of fibres joins
// the two grips.
ModelDefinition generate_network(const NetworkParameters& parameters,
                                 NetworkSummary* summary = nullptr);

// The model file text of a generated network (reads back through io::read_model_string to
// the same definition). `header` lines are written as '#' comments at the top.
std::string network_yaml(const ModelDefinition& definition,
                         const std::vector<std::string>& header = {});
// Generate and write the text in one go (comment header: parameters and summary).
std::string network_yaml(const NetworkParameters& parameters, NetworkSummary* summary = nullptr);

// --- building blocks, exposed for tests ---

struct Segment {
  Eigen::Vector3d a, b;
};
struct SegmentPair {
  int i = 0, j = 0;  // i < j
  double t1 = 0, t2 = 0, distance = 0;  // closest points (segment parameters in [0, 1])
};
// Closest points of two segments (Ericson, Real-Time Collision Detection 5.1.9).
SegmentPair closest_points(const Segment& s1, const Segment& s2);
// Every pair of segments closer than `distance`, found through a uniform grid (cell size
// `cell`, 0: chosen from the segments), sorted by (i, j).
std::vector<SegmentPair> close_segment_pairs(const std::vector<Segment>& segments, double distance,
                                             double cell = 0);

// Step 1 of generate_network: the fibres placed in the box (before links and trimming),
// with the ends cut by the faces x = 0 (left) and x = Lx (right); `draws` = attempts.
std::vector<Segment> place_fibres(const NetworkParameters& parameters, int* draws = nullptr,
                                  std::vector<char>* left = nullptr,
                                  std::vector<char>* right = nullptr);

}  // namespace sectio::model
