// liespline command-line tool.

#include <exception>
#include <memory>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "liespline/core/errors.hpp"
#include "help_format.hpp"
#include "subcommands.hpp"
#include "temporary_files.hpp"

int main(int argc, char** argv) {
  liespline::cli::remove_temporary_files_on_signals();
  CLI::App app{"liespline: cumulative B-splines on Lie groups (SO3, SE3, R3xSO3, Rn)", "liespline"};
  app.set_version_flag("--version", std::string("liespline ") + LIESPLINE_VERSION);
  app.require_subcommand(1);
  app.formatter(std::make_shared<liespline::cli::HelpFormatter>());  // inherited by the subcommands
  app.footer("Exit status: 0 success; 1 invalid input or I/O error (message on stderr); 2 command-line usage error.");
  liespline::cli::add_eval_command(app);
  liespline::cli::add_info_command(app);
  liespline::cli::add_simulate_command(app);
  liespline::cli::add_fit_command(app);
  liespline::cli::add_demo_command(app);
  liespline::cli::add_calibrate_command(app);
  liespline::cli::add_detect_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help and --version are "errors" with status 0
  } catch (const liespline::Error& e) {
    std::cerr << "liespline: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {  // e.g. std::bad_alloc: still a message, never an abort
    std::cerr << "liespline: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
