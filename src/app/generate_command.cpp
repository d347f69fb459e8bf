#include "app/generate_command.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <ostream>
#include <stdexcept>

#include "io/model_reader.hpp"
#include "io/safe_file.hpp"
#include "solve/linear_solver.hpp"

namespace sectio::app {

CLI::App* add_generate_command(CLI::App& app, GenerateOptions& o) {
  CLI::App* gen = app.add_subcommand("generate", "generate a model file");
  gen->require_subcommand(1);
  CLI::App* net = gen->add_subcommand(
      "network", "random fibre network or bundles with cross-links, vdW and grips (docs/generate.md)");
  model::NetworkParameters& p = o.network;
  net->add_option("--out,-o", o.out, "model file to write (atomically); default: standard output");
  net->add_flag("--quiet,-q", o.quiet, "no summary");
  net->add_option("--fibres,-n", p.fibres, "fibres placed in the box")->capture_default_str();
  // CLI11 would wrap -1 and 2^64 to 2^64 - 1: the text is checked before it is converted.
  net->add_option("--seed", p.seed, "seed of the random numbers (splitmix64)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            const bool digits = !s.empty() && s.size() <= 20 &&
                                std::all_of(s.begin(), s.end(),
                                            [](unsigned char c) { return std::isdigit(c); });
            errno = 0;
            if (digits) std::strtoull(s.c_str(), nullptr, 10);
            if (!digits || errno == ERANGE)
              return "expected an integer in 0..18446744073709551615, got " + s;
            return "";
          },
          "UINT64", "uint64"));
  net->add_option("--box", o.box, "box [0,Lx] x [0,Ly] x [0,Lz]: Lx Ly Lz (default 1 1 0.1)")
      ->expected(3);
  net->add_option("--length", p.fibre_length, "fibre length")->capture_default_str();
  net->add_option("--radius", p.radius, "fibre radius")->capture_default_str();
  net->add_option("--elements", p.elements, "elements of a full-length fibre")
      ->capture_default_str();
  net->add_option("--order", p.order, "Lagrange order of the centreline, 1..4")
      ->capture_default_str();
  net->add_option("--youngs-modulus,-E", p.youngs_modulus, "Young's modulus")
      ->capture_default_str();
  net->add_option("--poisson-ratio", p.poisson_ratio, "Poisson's ratio")->capture_default_str();
  net->add_option("--orientation", o.orientation, "random (isotropic 3D) | planar (xy) | aligned (x)")
      ->check(CLI::IsMember({"random", "planar", "aligned"}))
      ->capture_default_str();
  net->add_option("--spread", p.spread_deg, "aligned: largest angle from x, degrees")
      ->capture_default_str();
  net->add_option("--bundle-size", p.bundle_size, "fibres per parallel bundle")
      ->capture_default_str();
  net->add_option("--bundle-spacing", p.bundle_spacing,
                  "centre distance in a bundle (default d-min)");
  net->add_option("--d-min", p.d_min, "smallest centreline distance (default 3 radius)");
  net->add_option("--d-link", p.d_link, "cross-link closer pairs (default 6 radius)");
  net->add_option("--min-length", p.min_length, "shortest clipped fibre (default length/3)");
  net->add_option("--min-span", p.min_span, "shortest trimmed fibre (default length/12)");
  net->add_option("--eps-r", p.eps_r, "cross-link penalty, translational (default 6 EA/h)");
  net->add_option("--eps-psi", p.eps_psi, "cross-link penalty, rotational (default 20 EI/h)");
  net->add_flag("--no-trim", o.no_trim, "keep the dangling fibre ends");
  net->add_option("--max-draws", p.max_draws, "placement attempts (default 200 N + 1000)");
  net->add_option("--vdw-law", o.vdw_law, "none | quadrature | large_separation | small_gap")
      ->check(CLI::IsMember({"none", "quadrature", "large_separation", "small_gap"}))
      ->capture_default_str();
  o.vdw_k = net->add_option("--vdw-k", o.vdw_k_value,
                            "k of Phi = k x^-6 (default -5e-8 (E/1e4) (radius/0.005)^4)");
  net->add_option("--steric-k", p.steric_k, "k of a steric term k x^-12 (default none)");
  net->add_option("--x-reg", p.x_reg, "quadrature: Phi regularized below (default radius/2)");
  net->add_option("--resolution", p.resolution, "quadrature: cross-section order")
      ->capture_default_str();
  net->add_option("--g-reg", p.g_reg, "small_gap: regularization gap (default radius/4)");
  net->add_option("--cutoff", p.cutoff, "vdW cutoff, centroid distance (default 12 radius)");
  net->add_option("--points", p.points, "vdW Gauss points per element")->capture_default_str();
  net->add_option("--segments", p.segments, "vdW integration segments per element")
      ->capture_default_str();
  net->add_option("--test", o.test, "tension | shear")
      ->check(CLI::IsMember({"tension", "shear"}))
      ->capture_default_str();
  net->add_option("--shear-direction", o.shear_direction, "shear: y | z")
      ->check(CLI::IsMember({"y", "z"}))
      ->capture_default_str();
  net->add_option("--strain", p.strain, "grip displacement / Lx")->capture_default_str();
  net->add_option("--load-steps", p.load_steps, "load steps")->capture_default_str();
  net->add_option("--max-iterations", p.max_iterations, "Newton iterations per step")
      ->capture_default_str();
  net->add_option("--residual-tolerance", p.residual_tolerance, "Newton tolerance")
      ->capture_default_str();
  net->add_option("--linear-solver", p.linear_solver,
                  "solver.linear_solver of the model (default: the model file's default)")
      ->check(CLI::IsMember(solve::linear_solver_names()));
  net->add_flag("--no-vtu", o.no_vtu, "output: {vtu: false}");
  net->add_option("--title", p.title, "model title (default from the parameters)");
  return net;
}

int run_generate_network(GenerateOptions o, std::ostream& out, std::ostream& err) {
  using P = model::NetworkParameters;
  P& p = o.network;
  if (!o.box.empty()) p.box = Eigen::Vector3d(o.box[0], o.box[1], o.box[2]);
  p.orientation = o.orientation == "random"   ? P::Orientation::Random
                  : o.orientation == "aligned" ? P::Orientation::Aligned
                                               : P::Orientation::Planar;
  p.vdw_law = o.vdw_law == "none"               ? P::VdwLaw::None
              : o.vdw_law == "large_separation" ? P::VdwLaw::LargeSeparation
              : o.vdw_law == "small_gap"        ? P::VdwLaw::SmallGap
                                                : P::VdwLaw::Quadrature;
  p.test = o.test == "shear" ? P::Test::Shear : P::Test::Tension;
  p.shear_direction = o.shear_direction == "z" ? 2 : 1;
  p.trim = !o.no_trim;
  p.vtu = !o.no_vtu;
  if (o.vdw_k && o.vdw_k->count() > 0) p.vdw_k = o.vdw_k_value;
  model::NetworkSummary s;
  std::string text;
  try {
    text = model::network_yaml(p, &s);
  } catch (const model::NetworkParameterError& e) {
    err << "sectio generate network: --" << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "sectio generate network: " << e.what() << "\n";
    return 2;
  }
  // The model must be one that `sectio run` reads (a --title or --linear-solver the reader
  // refuses would else be found only by the run): read back before anything is written.
  try {
    io::read_model_string(text, o.out.empty() ? "(standard output)" : o.out);
  } catch (const std::exception& e) {
    err << "sectio generate network: the generated model is not valid (" << e.what()
        << "); check the options that go into it verbatim (--title, --linear-solver)\n";
    return 2;
  }
  std::ostream& summary = o.out.empty() ? err : out;
  if (o.out.empty()) {
    // A full disk or a closed pipe at standard output is an output failure, not success.
    if (!(out << text).flush()) {
      err << "sectio generate network: cannot write the model to standard output\n";
      return 4;
    }
  } else {
    try {
      io::write_file_atomically(o.out, text);
    } catch (const std::exception& e) {  // io::OutputError: names the file and the reason
      err << "sectio generate network: " << e.what() << "\n";
      return 4;
    }
  }
  if (!o.quiet) {
    summary << (o.out.empty() ? std::string("network") : o.out) << ": " << s.fibres
            << " fibres kept of " << s.placed << " placed (" << s.drawn << " draws; "
            << s.trimmed << " trimmed, " << s.dropped_short << " dropped by trimming, "
            << s.dropped_unconnected << " not connected to both grips), " << s.clamped
            << " clamped at x = 0, " << s.gripped << " gripped at x = Lx; " << s.cross_links
            << " cross-links; " << s.elements << " elements, " << s.nodes << " nodes, " << s.dofs
            << " dofs; generated in " << s.seconds << " s\n";
  }
  return 0;
}

}  // namespace sectio::app
