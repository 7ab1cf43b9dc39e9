// `micarl summarize --out MEAN.csv RUN.csv...`: the mean and standard deviation over seeds of
// one configuration, row by row, for the figures.
#include <boost/program_options.hpp>
#include <iostream>

#include "command_line.hpp"
#include "input_checks.hpp"
#include "results_table.hpp"
#include "summarize_command.hpp"

namespace micarl {

int summarize_command(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string out;
  std::vector<std::string> runs;
  po::options_description options("micarl summarize: mean and std over runs of one configuration");
  options.add_options()("help,h", "this list")("out", po::value(&out)->required(), "output CSV")(
      "runs", po::value(&runs)->multitoken(), "results files (positional)");
  po::positional_options_description positional;
  positional.add("runs", -1);
  po::variables_map vm;
  if (!parse_command_line(argc, argv, options, vm, positional)) return 0;
  check_output_path("--out", out, runs);  // before reading: `--out a.csv a.csv b.csv` would destroy run a
  std::vector<ResultsTable> tables;
  for (const auto& path : runs) tables.push_back(read_results(path));
  write_results(mean_over_runs(tables), out);
  return 0;
}

}  // namespace micarl
