// The option parsing every `micarl` subcommand shares.
#pragma once
#include <boost/program_options.hpp>
#include <iostream>

namespace micarl {

// Parses argv (argv[0] is the subcommand) into vm. With --help it prints the options and returns
// false: the caller exits 0. A bad option throws boost::program_options::error.
inline bool parse_command_line(int argc, char** argv, const boost::program_options::options_description& options,
                               boost::program_options::variables_map& vm,
                               const boost::program_options::positional_options_description& positional = {}) {
  namespace po = boost::program_options;
  // Exact option names only (no `--res` for `--results`); positional arguments only where the
  // command declares them (an empty description refuses any).
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  po::store(po::command_line_parser(argc, argv).options(options).positional(positional).style(style).run(), vm);
  if (vm.count("help")) {
    std::cout << options << "\n";
    return false;
  }
  po::notify(vm);
  return true;
}

}  // namespace micarl
