#pragma once
// Option combinations CLI11 cannot express are checked in the subcommand; they are still usage
// errors (exit status 2, message and "Run with --help" on stderr), not input errors.

#include <string>

#include <CLI/CLI.hpp>

namespace liespline::cli {

[[noreturn]] inline void throw_usage_error(const std::string& what) { throw CLI::ValidationError(what); }

}  // namespace liespline::cli
