// build/micarl: the package's one command-line program.
//   micarl train --algo micarl|dqn|a2c --env ID [options] [--config FILE.ini]
//   micarl replay --reference FILE.csv [--env ID]
//   micarl summarize --out MEAN.csv RUN.csv...
//   micarl claims --best ENV=nN-etaX... [--results DIR] [--out FILE.md]
//   micarl build-info
// Exit status: 0 success, 1 replay not exact, 2 bad input, 3 diverged run, 4 a CPU without the
// binary's instruction set (src/common/cpu_check.cpp, checked before main).
#include <sys/prctl.h>
#include <unistd.h>

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "common/algorithms.hpp"
#include "io/checkpoint.hpp"
#include "results/claims.hpp"
#include "common/input_checks.hpp"
#include "common/product_blocking.hpp"
#include "io/provenance.hpp"
#include "environment.hpp"
#include "cli/replay.hpp"
#include "io/run_log.hpp"
#include "results/summarize_command.hpp"

namespace micarl {
namespace {

constexpr int kBadInput = 2;
constexpr int kDiverged = 3;

po::options_description common_options(RunSpec& spec, std::string& config, std::string& seed, bool& estimate,
                                       bool& print_settings) {
  po::options_description common("Every algorithm");
  std::string algos, envs;
  for (const auto& a : algorithms()) algos += (algos.empty() ? "" : "|") + a.name;
  for (const auto& e : environment_ids()) envs += (envs.empty() ? "" : ", ") + e;
  common.add_options()
      ("help,h", "list every option with its default")
      ("config", po::value(&config), "INI file with the same keys (the command line overrides it)")
      ("algo", po::value(&spec.algo)->required(), algos.c_str())
      ("env", po::value(&spec.env_id)->required(), envs.c_str())
      ("seed", po::value(&seed)->default_value("1"), "random seed of the run (an integer >= 0)")
      ("eval-episodes", po::value(&spec.eval_episodes)->default_value(10),
       "eval_reward: fresh episodes per evaluation on a separate environment copy, the algorithm's own "
       "protocol (0: no evaluation)")
      ("eval-end-episodes", po::value(&spec.eval_end_episodes)->default_value(RunSpec().eval_end_episodes),
       "eval_end: fresh episodes at the end of every row for the policy then in force, their initial states "
       "the same for every algorithm at a given seed and row (0: the column is nan)")
      ("out", po::value(&spec.out)->default_value(""), "results CSV (written when the run completes)")
      ("quiet", po::bool_switch(&spec.quiet), "no progress lines on stderr")
      ("restart-stale-checkpoint", po::bool_switch(&spec.restart_stale_checkpoint),
       "a checkpoint written by another build of micarl is discarded with a message and the run starts over "
       "(without it: exit 2); make's runs use it, so that a new version of the code redoes the runs it "
       "interrupted instead of stopping")
      ("estimate-seconds", po::bool_switch(&estimate),
       "print the run's estimated wall time in seconds (one core of the machine REPRODUCE.md measured) and exit "
       "without training: `make slurm` sets its time limit from it")
      ("print-settings", po::bool_switch(&print_settings),
       "print the run's full effective settings (every option that shapes its results, one name=value a line, "
       "as its checkpoint is tagged) and exit without training: two commands that print the same lines make "
       "the same bytes, which `make sweep` uses to copy a grid setting already stored as a run of the paper")
      ("stop-with-parent", po::bool_switch(&spec.stop_with_parent),
       "stop (as by SIGTERM) when the process that started the run ends: make's runs use it, so that "
       "killing make never leaves a trainer writing");
  return common;
}

const Algorithm& find_algorithm(const std::string& name) {
  for (const auto& a : algorithms())
    if (a.name == name) return a;
  std::string known;
  for (const auto& a : algorithms()) known += " " + a.name;
  throw ConfigError("unknown algorithm '" + name + "' (known:" + known + ")");
}

// The text of an INI file; ConfigError naming the file when it is not a regular file (a FIFO or
// device is refused before it is opened for reading: it would block or never end), larger than
// 1 MiB, unreadable, or not text (a NUL or control byte: binary garbage would otherwise parse as
// nothing and end in "missing --algo"), and when it has a byte-order mark or a [section] (the
// trainer's configs have neither: every key is an option of the command line).
std::string config_text(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) throw ConfigError("config file " + path + " is a directory");
  std::string s;
  try {
    s = read_input_file(path, kConfigFileLimit);
  } catch (const InputFileError& e) {
    throw ConfigError(std::string("config file ") + e.what());
  }
  if (s.compare(0, 3, "\xEF\xBB\xBF") == 0)
    throw ConfigError("config file " + path + " starts with a byte-order mark (save it as plain UTF-8 or ASCII)");
  long line = 1;
  for (unsigned char c : s) {
    if (c == '\n') ++line;
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t')
      throw ConfigError("config file " + path + " is not a text INI file (byte " + printable(std::string(1, c)) +
                        " on line " + std::to_string(line) + ")");
  }
  std::istringstream lines(s);
  line = 0;
  for (std::string text; std::getline(lines, text);) {
    ++line;
    const auto first = text.find_first_not_of(" \t\r");
    if (first != std::string::npos && text[first] == '[')
      throw ConfigError("config file " + path + ":" + std::to_string(line) + ": a [section] line (" + printable(text) +
                        "): the trainer's configs have none, every key is an option name");
  }
  return s;
}

// No guessing of abbreviated option names (`--iter 2` is not `--iterations 2`).
constexpr int kExactStyle = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;

// Options of the INI file `path` into vm (values already in vm stay).
void store_config(const std::string& path, const po::options_description& options, po::variables_map& vm,
                  bool allow_unregistered) {
  std::istringstream in(config_text(path));
  try {
    const auto parsed = po::parse_config_file(in, options, allow_unregistered);
    for (const auto& option : parsed.options)  // it would be ignored: one config file per run
      if (option.string_key == "config")
        throw ConfigError(path + ": a 'config' key inside a config file (configs do not include each other)");
    po::store(parsed, vm);
  } catch (const po::error& e) {
    throw ConfigError(path + ": " + printable(e.what()));
  }
}

// The algorithm is named on the command line or in the config file: find it first, so that
// only its own options are accepted afterwards.
std::string algorithm_name(int argc, char** argv) {
  po::options_description first;
  std::string algo, config;
  first.add_options()("algo", po::value(&algo))("config", po::value(&config));
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(first).style(kExactStyle).allow_unregistered().run(), vm);
  po::notify(vm);
  if (algo.empty() && !config.empty()) {
    store_config(config, first, vm, /*allow_unregistered=*/true);
    po::notify(vm);
  }
  return algo;
}

// --stop-with-parent: the kernel sends SIGTERM when the parent ends (it may have ended already).
void stop_with_parent() {
  if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) throw ConfigError("--stop-with-parent: prctl failed");
  if (::getppid() == 1) std::raise(SIGTERM);
}

int train(int argc, char** argv) {
  RunSpec spec;
  std::string config, seed;
  bool estimate = false, print_settings = false;
  po::options_description common = common_options(spec, config, seed, estimate, print_settings);

  const std::string name = algorithm_name(argc, argv);
  bool help = false;
  for (int i = 1; i < argc; ++i) help |= std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h";
  if (help || name.empty()) {
    po::options_description all("micarl train: one training run");
    all.add(common);
    for (const auto& a : algorithms()) {
      po::options_description own("--algo " + a.name + ": " + a.summary);
      a.add_options(own);
      all.add(own);
    }
    std::cout << all << "\n";
    if (help) return 0;
    throw ConfigError("missing --algo");
  }
  const Algorithm& algorithm = find_algorithm(name);
  po::options_description own(algorithm.name);
  algorithm.add_options(own);
  po::options_description accepted;
  accepted.add(common).add(own);

  po::variables_map vm;
  // No positional arguments (`train ... x.csv` without --out would store nothing; `--eta 0.1 0.5`
  // would use 0.1): an empty positional description refuses them.
  {
    // Every word without an option before it is collected, to be refused by name.
    std::vector<std::string> words;
    po::options_description parsing;
    parsing.add(accepted).add_options()("positional-words", po::value(&words)->multitoken());
    po::positional_options_description positional;
    positional.add("positional-words", -1);
    po::store(po::command_line_parser(argc, argv).options(parsing).positional(positional).style(kExactStyle).run(), vm);
    if (vm.count("positional-words")) {
      std::string list;
      for (const auto& w : vm["positional-words"].as<std::vector<std::string>>())
        list += std::string(list.empty() ? "" : ", ") + "'" + printable(w) + "'";
      throw ConfigError("a value without an option is refused (" + list + "): every value follows its option, as --out FILE");
    }
  }
  if (vm.count("config"))  // values already set on the command line stay
    store_config(vm["config"].as<std::string>(), accepted, vm, /*allow_unregistered=*/false);
  po::notify(vm);
  if (spec.stop_with_parent) stop_with_parent();
  spec.seed = parse_seed(seed);
  check_real_options(vm);
  if (!spec.out.empty() && !estimate && !print_settings)  // the result and every file derived from it
    check_outputs({{"--out", spec.out},
                   {"--out's provenance", provenance_path(spec.out)},
                   {"--out's checkpoint", spec.out + ".checkpoint"}},
                  {config});
  spec.settings = run_settings(vm, spec);
  make_environment(spec.env_id);  // unknown environment: ConfigError-like failure before any work
  // Each evaluation episode holds an environment copy while the episodes run side by side.
  constexpr int kMaxEvaluationEpisodes = 100000;
  for (auto [name, value] : {std::pair<const char*, int>{"eval-episodes", spec.eval_episodes},
                             {"eval-end-episodes", spec.eval_end_episodes}})
    if (value < 0 || value > kMaxEvaluationEpisodes)
      throw ConfigError(std::string("--") + name + " must be from 0 to " + std::to_string(kMaxEvaluationEpisodes) +
                        " (got " + std::to_string(value) + ")");
  if (estimate) {
    std::printf("%.0f\n", std::ceil(estimated_seconds(algorithm, vm, spec)));
    return 0;
  }
  if (print_settings) {
    std::fputs(spec.settings.c_str(), stdout);
    return 0;
  }
  try {
    algorithm.run(vm, spec);
  } catch (const Divergence&) {
    if (!spec.out.empty()) discard_checkpoint(spec.out);
    throw;
  }
  return 0;
}

int usage() {
  std::cerr << "usage: micarl train --algo micarl|dqn|a2c --env ID [options]   (micarl train --help)\n"
               "       micarl replay --reference FILE.csv [--env ID]\n"
               "       micarl summarize --out MEAN.csv RUN.csv...\n"
               "       micarl claims --best ENV=nN-etaX... [--results DIR] [--out FILE.md]\n"
               "       micarl build-info   (the source and instruction set this binary was built from and for)\n";
  return kBadInput;
}


// Standard output is flushed and checked before the exit status is given: a full disk, a closed
// pipe (SIGPIPE is ignored: write fails with EPIPE) or /dev/full gives exit 2 with a message,
// never a silent 0 with a cut result (claims, summarize, build-info, --estimate-seconds and
// --print-settings are read by make and scripts).
int checked_exit(int status) {
  std::cout.flush();
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) || std::cout.fail();
  if (failed) {
    const int error = errno;
    std::fprintf(stderr, "micarl: cannot write to standard output: %s\n", error ? std::strerror(error) : "write error");
    return kBadInput;
  }
  return status;
}

int run_command(int argc, char** argv) {
  const std::string command = argv[1];
  record_command_line(argc, argv);
  try {
    if (command == "train") return train(argc - 1, argv + 1);
    if (command == "replay") return replay_command(argc - 1, argv + 1);
    if (command == "summarize") return summarize_command(argc - 1, argv + 1);
    if (command == "claims") return claims_command(argc - 1, argv + 1);
    if (command == "build-info") {  // what this binary was built from and for (as in every RESULT.provenance)
      std::cout << build_info_text();
      return 0;
    }
    if (command == "--help" || command == "-h" || command == "help") {
      usage();
      return 0;
    }
    std::cerr << "micarl: unknown command '" << command << "'\n";
    return usage();
  } catch (const std::bad_alloc&) {
    std::cerr << "micarl: out of memory: the run needs more memory than the system could give\n";
    return kBadInput;
  } catch (const Divergence& e) {
    std::cerr << "micarl: " << printable(e.what()) << "; nothing was stored\n";
    return kDiverged;
  } catch (const std::exception& e) {  // bad options, values or files: one line naming the problem
    std::cerr << "micarl: " << printable(e.what()) << "\n";
    return kBadInput;
  }
}

}  // namespace
}  // namespace micarl

int main(int argc, char** argv) {
  using namespace micarl;
  if (argc < 2) return usage();
  // The same bytes on every machine that runs this binary: Eigen's product blocks no longer
  // follow this CPU's cache (src/common/product_blocking.hpp).
  pin_product_blocking();
  // A file-size limit (ulimit -f) makes write(2) fail with EFBIG, reported like a full disk,
  // instead of killing the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  // A closed pipe makes write(2) fail with EPIPE instead of killing the process silently (status
  // 141): a run whose progress pipe closed goes on and stores its result (its progress lines are
  // lost); a failed write to standard output gives exit 2 (checked_exit).
  std::signal(SIGPIPE, SIG_IGN);
  return checked_exit(run_command(argc, argv));
}
