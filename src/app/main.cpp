// sectio command line.
//   sectio run MODEL [--out DIR] [--quiet]      static solve of a model file
//   sectio section FILE [--hessian] [--table OUT] one section-section interaction
//   sectio plot DIR [--out D] [--node B:I] [--force F] [--render FIELD] ...  PNG plots
//   sectio generate network [options] [--out FILE]  random fibre network model file
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/command_guard.hpp"
#include "app/generate_command.hpp"
#include "app/run_command.hpp"
#include "app/section_command.hpp"
#include "io/version.hpp"
#include "solve/distributed.hpp"

namespace {

// `sectio plot`: runs python/tools/sectio_plot.py with Debian's interpreter. The script is
// looked up in $SECTIO_TOOLS_DIR, next to the executable in the install tree
// (<prefix>/bin/../share/sectio/tools), then in the source tree the build came from.
std::string find_plot_script() {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("SECTIO_TOOLS_DIR")) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path() / ".." / "share" / "sectio" / "tools");
    dirs.push_back(exe.parent_path() / "python" / "tools");
  }
#ifdef SECTIO_TOOLS_SOURCE_DIR
  dirs.emplace_back(SECTIO_TOOLS_SOURCE_DIR);
#endif
  for (const fs::path& d : dirs)
    if (fs::is_regular_file(d / "sectio_plot.py", ec)) return (d / "sectio_plot.py").string();
  return "";
}

int run_plot_command(const std::vector<std::string>& script_args) {
  const std::string script = find_plot_script();
  if (script.empty()) {
    std::cerr << "error: sectio_plot.py not found (set SECTIO_TOOLS_DIR to its folder)\n";
    return 2;
  }
  std::vector<std::string> args{"/usr/bin/python3", script};
  args.insert(args.end(), script_args.begin(), script_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) {
    std::cerr << "error: cannot start /usr/bin/python3\n";
    return 2;
  }
  if (pid == 0) {
    execv(argv[0], argv.data());
    std::perror("sectio plot: /usr/bin/python3");
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 2;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 2;
}

int run_command_line(int argc, char** argv) {
  CLI::App app{"sectio: geometrically exact beams with section-section interaction potentials"};
  app.require_subcommand(1);
  app.set_version_flag("--version,-V", std::string("sectio ") + sectio::io::version());

  sectio::app::RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "solve a model file (YAML), write results");
  run_cmd->add_option("model", run.model_file, "model file")->required();
  run_cmd->add_option("--out,-o", run.out_dir, "output directory (default results/<model>)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "print nothing but errors (on standard error)");
  run_cmd->add_option("--set", run.overrides,
                      "KEY=VALUE: replace (or add) a model key before the file is read, e.g. "
                      "--set solver.load_steps=20 --set beams[0].elements=8 (VALUE is YAML); "
                      "repeatable")
      ->allow_extra_args(false);
  run_cmd->add_flag("--restart", run.restart,
                    "continue from the last converged step in OUT/result.json");
  run_cmd->add_option("--stop-after-steps", run.stop_after_steps,
                      "stop after converged step N as if interrupted (exit 5; --restart "
                      "continues)")
      ->check(CLI::NonNegativeNumber);

  std::string section_file, table_out;
  bool hessian = false;
  CLI::App* sec_cmd =
      app.add_subcommand("section", "evaluate one section-section interaction, print JSON");
  sec_cmd->add_option("file", section_file, "section file (YAML or JSON)")->required();
  sec_cmd->add_flag("--hessian", hessian, "also print the Hessian");
  sec_cmd->add_option("--table", table_out, "build a tabulated law and write it to this file");

  std::string plot_dir, plot_out, plot_node, plot_render, plot_force, plot_against, plot_area,
      plot_length, plot_dpi;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "PNG plots (and CSV numbers) of a result folder: force-displacement, stress-strain, "
      "energy split, tracked quantities, load-displacement, Newton convergence "
      "(docs/plots/README.md)");
  plot_cmd->add_option("dir", plot_dir, "result folder of 'sectio run' (result.json, sectio.pvd)")
      ->required();
  plot_cmd->add_option("--out,-o", plot_out, "output folder (default DIR/plots)");
  plot_cmd->add_option("--node", plot_node,
                       "beam:index for the load-displacement curve (default: last node of the "
                       "first beam)");
  plot_cmd->add_option("--force", plot_force,
                       "WHAT[:COMPONENT] of the force-displacement plot: grip (supports with "
                       "prescribed motion, summed; the default if any), clamp (fixed "
                       "supports), a coupling name, BEAM or BEAM/NODE (NODE: index, start, "
                       "end); COMPONENT: x, y, z, norm, along (the grip's motion; default "
                       "for a grip, else norm)");
  plot_cmd->add_option("--against", plot_against,
                       "abscissa of the force-displacement plot: displacement (default; a "
                       "coupling's gap, for a fixed support that of --node), load_factor, time");
  plot_cmd->add_option("--area", plot_area,
                       "reference cross-section area A0 of the stress-strain plot (default: "
                       "the reference bounding box across the grip axis)");
  plot_cmd->add_option("--length", plot_length,
                       "reference length L0 of the stress-strain plot (default: grip-clamp "
                       "distance)");
  plot_cmd->add_option("--dpi", plot_dpi, "resolution of the PNG plots (default 100: 640 x 480)");
  plot_cmd->add_option("--render", plot_render,
                       "also render the deformed beams as tubes coloured by this field "
                       "(bending_moment, displacement, energy_density, force, ...), with axes, "
                       "beam names, couplings and supports");

  sectio::app::GenerateOptions generate;
  CLI::App* gen_net_cmd = sectio::app::add_generate_command(app, generate);

  try {
    const sectio::app::Activity parsing("", "parsing the command line");
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  using sectio::app::Activity;
  if (*run_cmd) {
    const Activity doing(run.model_file, "running the model");
    return sectio::app::run_model(run, std::cout, std::cerr);
  }
  if (*gen_net_cmd) {
    const Activity doing(generate.out, "generating a network model");
    return sectio::app::run_generate_network(generate, std::cout, std::cerr);
  }
  if (*plot_cmd) {
    const Activity doing(plot_dir, "plotting the results");
    std::vector<std::string> a{plot_dir};
    if (!plot_out.empty()) a.insert(a.end(), {"--out", plot_out});
    if (!plot_node.empty()) a.insert(a.end(), {"--node", plot_node});
    if (!plot_force.empty()) a.insert(a.end(), {"--force", plot_force});
    if (!plot_against.empty()) a.insert(a.end(), {"--against", plot_against});
    if (!plot_area.empty()) a.insert(a.end(), {"--area", plot_area});
    if (!plot_length.empty()) a.insert(a.end(), {"--length", plot_length});
    if (!plot_dpi.empty()) a.insert(a.end(), {"--dpi", plot_dpi});
    if (!plot_render.empty()) a.insert(a.end(), {"--render", plot_render});
    return run_plot_command(a);
  }
  if (*sec_cmd) {
    const Activity doing(section_file, "evaluating the section file");
    return sectio::app::run_section_command(section_file, hessian, table_out, std::cout,
                                            std::cerr);
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun with several ranks: MPI and PETSc first (solve/distributed.hpp).
  if (const std::string e = sectio::solve::mpi::start(&argc, &argv); !e.empty()) {
    std::cerr << "error: " << e << "\n";
    return 2;
  }
  struct Finish {
    ~Finish() { sectio::solve::mpi::finish(); }
  } finish_at_exit;
  // Every exception that escapes a command ends here: one located line, exit 2 or 4
  // (app/command_guard.hpp), never std::terminate.
  return sectio::app::run_guarded(std::cerr, [&] { return run_command_line(argc, argv); });
}
