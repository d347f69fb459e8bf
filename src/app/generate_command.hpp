#pragma once
// `sectio generate network [options] [--out FILE]`: a random fibre network or bundle model
// (model/network_generator.hpp) written as a model file, with a summary (fibres kept,
// elements, nodes, dofs, cross-links). Options and defaults: docs/generate.md.
#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

#include "model/network_generator.hpp"

namespace sectio::app {

struct GenerateOptions {
  model::NetworkParameters network;
  std::string out;  // empty: the model file goes to standard output, the summary to err
  bool quiet = false;
  // set by the parser: options given on the command line whose default depends on others
  std::string orientation = "planar", vdw_law = "quadrature", test = "tension",
              shear_direction = "y";
  std::vector<double> box;
  bool no_trim = false, no_vtu = false;
  CLI::Option* vdw_k = nullptr;
  double vdw_k_value = 0;
};

// Adds `generate` with its subcommand `network` to `app`; returns the `network` subcommand
// (true after parsing when it was chosen).
CLI::App* add_generate_command(CLI::App& app, GenerateOptions& options);

// Runs the command: 0 written, 2 bad parameters or no network (message on err), 4 the file
// could not be written.
int run_generate_network(GenerateOptions options, std::ostream& out, std::ostream& err);

}  // namespace sectio::app
