// The generated blocks of the report (src/results/report.hpp), on a hand-made results tree whose numbers
// are known: each kind's rendering, the text around the blocks kept, the marker errors, and
// `claims --report` / `--check-report` end to end.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cli_helpers.hpp"
#include "results/latex.hpp"
#include "results/report.hpp"
#include "io/run_log.hpp"

using namespace micarl;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = "build/test_report";

// One run of 20 rows under ROOT/runs that all hold these values: its final values are these values.
void write_run_in(const std::string& root, const std::string& config, int seed, double reward, double eval_reward = 300,
                  double loss = 0.25, double entropy = 0.5, double kl = 0.125) {
  const std::string dir = root + "/runs/" + config;
  fs::create_directories(dir);
  std::ofstream f(dir + "/seed" + std::to_string(seed) + ".csv");
  f << RunLog::header(RunSchema::micarl, false) << "\n";
  for (int row = 1; row <= 20; ++row)
    f << row << "," << row * 10000 << "," << reward << "," << eval_reward << "," << loss << "," << entropy << "," << kl
      << ",10,1.0\n";
}

// The same in the fixture tree.
void write_run(const std::string& config, int seed, double reward, double eval_reward = 300, double loss = 0.25,
               double entropy = 0.5, double kl = 0.125) {
  write_run_in(kRoot, config, seed, reward, eval_reward, loss, entropy, kl);
}

// RUN's provenance file: a comment, then `lines`.
void write_provenance(const std::string& config, int seed, const std::string& lines) {
  std::ofstream(kRoot + "/runs/" + config + "/seed" + std::to_string(seed) + ".provenance") << "# by hand\n" << lines;
}

// The fixture tree, once: MicaRL CartPole on five seeds (final rewards 401..405), DQN CartPole on
// seeds 1, 2 and 4 (no entropy or KL, as DQN), A2C CartPole not stored, two settings of the sweep,
// and provenance files for some of the runs.
const std::string& fixture() {
  static const bool made = [] {
    fs::remove_all(kRoot);
    const std::string micarl = "micarl-CartPole-v1-n10-eta0.1", dqn = "dqn-CartPole-v1";
    for (int seed = 1; seed <= 5; ++seed) write_run(micarl, seed, 400 + seed);
    for (int seed : {1, 2, 4}) write_run(dqn, seed, 100 * seed, 200, 0.25, NAN, NAN);
    write_run("sweep/micarl-CartPole-v1-n10-eta0.1-E64", 1, 500);
    write_run("sweep/micarl-CartPole-v1-n50-eta5-E128", 1, 123.5);
    const double walls[] = {30, 31, 35, 210};
    for (int seed = 1; seed <= 4; ++seed)
      write_provenance(micarl, seed, "cpu = Test CPU A\nwall_seconds = " + std::to_string(walls[seed - 1]) + "\nresumed_from_checkpoint = no\n");
    write_provenance(micarl, 5, "cpu = Test CPU C\n");  // no wall time: stored without provenance
    write_provenance(dqn, 1, "cpu = Test CPU B\nwall_seconds = 7200\nresumed_from_checkpoint = no\n");
    write_provenance(dqn, 2, "cpu = Test CPU B\nwall_seconds = 3600.0\nresumed_from_checkpoint = yes\n");
    write_provenance("sweep/micarl-CartPole-v1-n10-eta0.1-E64", 1,
                     "cpu = Test CPU A\nwall_seconds = 30\ncopied_from = " + kRoot + "/runs/" + micarl + "/seed1.csv\n");
    // The authors' numbers: two seeds of their code (CR LF, as theirs), their repository's CartPole figure.
    fs::create_directories(kRoot + "/anchors/authors-code");
    fs::create_directories(kRoot + "/anchors/authors-repository-figures");
    for (const auto& [seed, values] : {std::pair<int, const char*>{1, "500,0.01,0.001,0.6,25"}, {2, "450,0.03,0.002,0.7,30"}}) {
      std::ofstream f(kRoot + "/anchors/authors-code/authors-cartpole-n10-eta0.1-seed" + std::to_string(seed) + ".csv");
      f << "iteration,steps,reward,loss,kl,entropy,seconds\r\n";
      for (int row = 1; row <= 12; ++row) f << row << "," << row * 10000 << "," << values << "\r\n";
    }
    std::ofstream figure(kRoot + "/anchors/authors-repository-figures/CartPole-v1.csv");
    figure << "row,reward_MicaRL,reward_DQN,reward_A2C\n";
    for (int row = 1; row <= 10; ++row) figure << row << ",490,420,380\n";
    return true;
  }();
  (void)made;
  return kRoot;
}

// The package's own registry (configs/experiments.mk): its environments, best settings, seeds and grid.
ClaimInputs inputs() {
  ClaimInputs in;
  in.results_dir = fixture();
  apply_registry(in, read_registry("configs/experiments.mk"));
  in.ablations.clear();  // (each test names its own)
  return in;
}

// A block rendered from the fixture.
std::string rendered(const std::string& kind, const std::vector<std::string>& args) {
  const ClaimInputs in = inputs();
  const auto checks = evaluate_claims(in);
  const std::vector<AblationCheck> ablations;
  return render_block(kind, args, {checks, ablations, in});
}

// The message of the std::invalid_argument that parsing TEXT (as "R.md") throws.
std::string parse_error(const std::string& text) {
  try {
    parse_report("R.md", text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

const std::string kBest = "--best CartPole-v1=n10-eta0.1 Acrobot-v1=n50-eta1 Pendulum-v1=n50-eta0.1 MountainCar-v0=n50-eta0.1";

}  // namespace

TEST_CASE("final-values: mean ± std and each seed's final reward, '3 of 5' seeds, 'not run', '–' for a NaN column") {
  CHECK(rendered("final-values", {"micarl-CartPole-v1-n10-eta0.1", "dqn-CartPole-v1", "a2c-CartPole-v1"}) ==
        "| configuration | seeds | final reward: mean ± std | per seed | final evaluation reward | final eval_end | final loss | final "
        "entropy | final KL |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
        "| `micarl-CartPole-v1-n10-eta0.1` | 5 | 403 ± 1.4 | 401, 402, 403, 404, 405 | 300 ± 0 | – | 0.25 ± 0 | 0.5 ± 0 | 0.125 ± 0 |\n"
        "| `dqn-CartPole-v1` | 3 of 5 | 233.3 ± 1.2e+02 | 100, 200, –, 400, – | 200 ± 0 | – | 0.25 ± 0 | – | – |\n"
        "| `a2c-CartPole-v1` | not run | not run | not run | not run | not run | not run | not run | not run |\n");
  CHECK_THROWS_WITH_AS(rendered("final-values", {}), doctest::Contains("final-values takes the configurations"),
                       std::invalid_argument);
}

TEST_CASE("final-values: the final eval_end only when every stored seed has the column") {
  const std::string root = "build/test_report_eval_end";
  fs::remove_all(root);
  ClaimInputs in = inputs();
  in.results_dir = root;
  const std::vector<AblationCheck> none;
  const std::string config = "micarl-CartPole-v1-n10-eta0.1";
  // Seed K's rows hold eval_end 400 + K (seeds 1-5): mean 403, population std 1.4.
  const auto write = [&](int seed, bool with_eval_end) {
    fs::create_directories(root + "/runs/" + config);
    std::ofstream f(root + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv");
    f << RunLog::header(RunSchema::micarl, with_eval_end) << "\n";
    for (int row = 1; row <= 20; ++row)
      f << row << "," << row * 10000 << ",450,300,0.25,0.5,0.125,10,1.0" << (with_eval_end ? "," + std::to_string(400 + seed) : "") << "\n";
  };
  for (int seed = 1; seed <= 5; ++seed) write(seed, true);
  const auto cell = [&] {
    const std::string table = render_block("final-values", {config}, {{}, none, in});
    const std::string line = table.substr(table.rfind("| `"));
    std::vector<std::string> cells;
    for (size_t at = 1, next; (next = line.find(" | ", at)) != std::string::npos; at = next + 3) cells.push_back(line.substr(at, next - at));
    return cells.at(5);
  };
  CHECK(cell() == "403 ± 1.4");
  write(3, false);  // one seed without the column: no mean over the other four
  CHECK(cell() == "–");
  fs::remove_all(root);
}

TEST_CASE("sweep: seed 1's final reward over eta by (n, E), '–' where not stored, and how many of the 30 are") {
  const std::string table = rendered("sweep", {"CartPole-v1"});
  CHECK(table.rfind("| eta | n = 10, E = 64 | n = 10, E = 128 | n = 20, E = 64 | n = 20, E = 128 | n = 50, E = 64 | n = 50, "
                    "E = 128 |\n|---|---|---|---|---|---|---|\n| 0.01 | – | – | – | – | – | – |\n| 0.1 | 500 | – | – | – | – | – |\n",
                    0) == 0);
  CHECK(table.find("\n| 5 | – | – | – | – | – | 123.5 |\n\n2 of 30 settings stored.\n") != std::string::npos);
  CHECK(rendered("sweep", {"Acrobot-v1"}).find("\n0 of 30 settings stored.\n") != std::string::npos);
  CHECK_THROWS_WITH_AS(rendered("sweep", {"Nope-v0"}), "sweep: unknown environment 'Nope-v0'", std::invalid_argument);
}

TEST_CASE("cost: per class of runs, median (min–max) and total wall time from the provenance files, the CPUs, the resumed runs and the copies") {
  CHECK(rendered("cost", {}) ==
        "| runs of | stored | timed | wall time per run: median (min–max) | total |\n"
        "|---|---|---|---|---|\n"
        "| `dqn-CartPole-v1` | 3 | 2 | 90.0 min (60.0 min–2.0 h) | 3.0 h |\n"
        "| `micarl-CartPole-v1-n10-eta0.1` | 5 | 4 | 33 s (30 s–3.5 min) | 5.1 min |\n"
        "| `sweep micarl-CartPole-v1-n10-E64` | 1 | 0 | – | – |\n"
        "| `sweep micarl-CartPole-v1-n50-E128` | 1 | 0 | – | – |\n"
        "| **all** | 10 | 6 | 2.0 min (30 s–2.0 h) | 3.1 h |\n"
        "\n"
        "CPUs: Test CPU A (4 runs), Test CPU B (2 runs). 1 run resumed from a checkpoint: the wall time of each counts "
        "its work before and after the checkpoint, not the work lost after it. 1 run of the grid is a copy of the paper's "
        "run with the same settings (its provenance says which): no time, not timed.\n");
  CHECK_THROWS_WITH_AS(rendered("cost", {"x"}), "cost takes no arguments (got 'x')", std::invalid_argument);
}

TEST_CASE("summary and verdicts: the counts of results/claims.md and the rows of the claims asked for, verdict in bold") {
  const ClaimInputs in = inputs();
  const auto checks = evaluate_claims(in);
  CHECK(rendered("summary", {}) == verdict_summary(checks) + ".\n");
  std::string rows = "| claim | statement | criterion | measured at seeds 1-5 | verdict at seeds 1-5 | at seeds 1-10 |\n"
                     "|---|---|---|---|---|---|\n";
  int shown = 0;
  const auto cell = [](std::string text) {  // a bar of the text escaped, as the table writes it
    for (size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.insert(at, "\\");
    return text;
  };
  for (const auto& c : checks)
    if (c.claim == "C1" || c.claim == "C5")
      rows += "| " + c.claim + " | " + cell(c.what) + " | " + cell(c.criterion) + " | " + cell(c.measured) + " | **" +
                  cell(c.verdict) + "** | **" + cell(c.verdict10) + "**" + (c.measured10.empty() ? "" : ": " + cell(c.measured10)) +
                  " |\n",
          ++shown;
  CHECK(shown > 2);
  CHECK(rendered("verdicts", {"C5", "C1"}) == rows);  // in the checks' order
  CHECK_THROWS_WITH_AS(rendered("verdicts", {"C1", "C9"}), "verdicts: no check of claim 'C9'", std::invalid_argument);
  // The coverage block is the study the claims command computed, as given.
  const std::vector<AblationCheck> none;
  CHECK(render_block("coverage", {}, {checks, none, in, "| a |\n"}) == "| a |\n");
  CHECK_THROWS_WITH_AS(render_block("coverage", {}, {checks, none, in}), "coverage: the coverage study was not computed",
                       std::invalid_argument);
}

TEST_CASE("a report keeps every byte outside its blocks and its marker lines; a block's old lines are replaced") {
  const ClaimInputs in = inputs();
  const auto checks = evaluate_claims(in);
  const std::vector<AblationCheck> ablations;
  const ReportSources sources{checks, ablations, in};
  const std::string before = "# Title\r\n\ntrailing spaces   \n  <!-- begin generated: summary -->\nold line\nanother\n"
                             "<!-- end generated -->\nbetween\n<!-- begin generated:   sweep    CartPole-v1 -->\n"
                             "<!-- end generated -->\nno final newline";
  const Report report = parse_report("R.md", before);
  std::vector<std::string> stale;
  const std::string after = render_report(report, sources, &stale);
  CHECK(after == "# Title\r\n\ntrailing spaces   \n  <!-- begin generated: summary -->\n" + verdict_summary(checks) +
                     ".\n<!-- end generated -->\nbetween\n<!-- begin generated:   sweep    CartPole-v1 -->\n" +
                     rendered("sweep", {"CartPole-v1"}) + "<!-- end generated -->\nno final newline");
  CHECK(stale == std::vector<std::string>{"summary", "sweep CartPole-v1"});
  // Rendered again: nothing is stale, nothing changes.
  stale.clear();
  CHECK(render_report(parse_report("R.md", after), sources, &stale) == after);
  CHECK(stale.empty());
  // A file without blocks comes back as it is.
  CHECK(render_report(parse_report("R.md", "plain\ntext"), sources) == "plain\ntext");
  // A bad argument names the block's line.
  CHECK_THROWS_WITH_AS(render_report(parse_report("R.md", "a\n<!-- begin generated: verdicts C9 -->\n<!-- end generated -->\n"), sources),
                       "R.md:2: verdicts: no check of claim 'C9'", std::invalid_argument);
}

TEST_CASE("a malformed, unmatched or nested marker or an unknown kind is an error naming FILE:LINE") {
  const std::string end = "<!-- end generated -->\n";
  CHECK(parse_error("a\n\n<!-- begin generated: figures x -->\n" + end) ==
        "R.md:3: unknown generated block 'figures' (known: ablations, anchors, authors-runs, bench, bench-targets, changes, cost, coverage, "
        "final-values, status, summary, sweep, verdicts)");
  CHECK(parse_error("a\n<!-- begin generated: summary -->\nb\n") == "R.md:2: the block 'summary' begun here has no end marker");
  CHECK(parse_error("a\nb\n" + end) == "R.md:3: an end marker without a begin marker");
  CHECK(parse_error("<!-- begin generated: summary -->\n<!-- begin generated: cost -->\n" + end + end) ==
        "R.md:2: a begin marker inside the block begun at line 1 (blocks do not nest)");
  CHECK(parse_error("x\n<!-- begin generated: -->\n" + end) == "R.md:2: a begin marker without a KIND");
  CHECK(parse_error("<!-- begin generated summary -->\n" + end).rfind("R.md:1: a begin marker reads", 0) == 0);
  CHECK(parse_error("<!-- begin generated: summary -->\n<!-- end generated: summary -->\n").rfind("R.md:2: an end marker reads", 0) == 0);
}

TEST_CASE("claims --report rewrites the blocks in place; --check-report then says every block is current, and names a tampered one") {
  const std::string results = fixture(), dir = "build/test_report_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string report = dir + "/R.md", out = dir + "/claims.md";
  const std::string text = "# Report\n\n<!-- begin generated: final-values micarl-CartPole-v1-n10-eta0.1 -->\n"
                           "typed by hand\n<!-- end generated -->\n\nThe end.\n";
  { std::ofstream(report) << text; }
  const std::string claims = "build/micarl claims --results " + results + " " + kBest + " --out " + out;
  REQUIRE(micarl::testing::run_shell(claims + " --report " + report + " >/dev/null 2>" + dir + "/err") == 0);
  const std::string written = micarl::testing::read_text(report);
  CHECK(written == "# Report\n\n<!-- begin generated: final-values micarl-CartPole-v1-n10-eta0.1 -->\n" +
                       rendered("final-values", {"micarl-CartPole-v1-n10-eta0.1"}) + "<!-- end generated -->\n\nThe end.\n");
  const std::string check = claims + " --check-report " + report + " >" + dir + "/check 2>" + dir + "/err";
  CHECK(micarl::testing::run_shell(check) == 0);
  CHECK(micarl::testing::read_text(dir + "/check") == report + ": every generated block is current\n");

  // A tampered block: exit 1, its line, and nothing written.
  std::string tampered = written;
  tampered.replace(tampered.find("403 ± 1.4"), 3, "404");
  { std::ofstream(report) << tampered; }
  CHECK(micarl::testing::run_shell(check) == 1);
  CHECK(micarl::testing::read_text(dir + "/check") ==
        report + ": the generated block 'final-values micarl-CartPole-v1-n10-eta0.1' is not what the stored results give (run make claims)\n");
  CHECK(micarl::testing::read_text(report) == tampered);

  // A stale --out: its own line, exit 1, not rewritten.
  { std::ofstream(report) << written; }
  { std::ofstream(out) << "an old report\n"; }
  CHECK(micarl::testing::run_shell(check) == 1);
  CHECK(micarl::testing::read_text(dir + "/check") == out + ": the claims report is not what the stored results give (run make claims)\n" +
                                                  report + ": every generated block is current\n");
  CHECK(micarl::testing::read_text(out) == "an old report\n");

  // The article's generated tables (--latex): current once written, named when stale (make paper).
  const std::string latex = dir + "/claims.tex";
  REQUIRE(micarl::testing::run_shell(claims + " --latex " + latex + " >/dev/null 2>" + dir + "/err") == 0);  // --out too
  const std::string with_latex = claims + " --latex " + latex + " --check-report " + report + " >" + dir + "/check 2>" + dir + "/err";
  CHECK(micarl::testing::run_shell(with_latex) == 0);
  { std::ofstream(latex, std::ios::app) << "% a line added by hand\n"; }
  CHECK(micarl::testing::run_shell(with_latex) == 1);
  CHECK(micarl::testing::read_text(dir + "/check") ==
        latex + ": the article's generated LaTeX is not what the stored results give (run make paper)\n" +
        report + ": every generated block is current\n");
  fs::remove(latex);
  CHECK(micarl::testing::run_shell(with_latex) == 1);  // missing: stale too

  // A malformed marker: exit 2 naming the line, and neither file written.
  { std::ofstream(out) << "an old report\n"; }
  { std::ofstream(report) << "x\n<!-- end generated -->\n"; }
  CHECK(micarl::testing::run_shell(claims + " --report " + report + " >/dev/null 2>" + dir + "/err") == 2);
  CHECK(micarl::testing::read_text(dir + "/err").find(report + ":2: an end marker without a begin marker") != std::string::npos);
  CHECK(micarl::testing::read_text(out) == "an old report\n");
  CHECK(micarl::testing::run_shell(claims + " --check-report " + dir + "/missing.md >/dev/null 2>" + dir + "/err") == 2);
  CHECK(micarl::testing::read_text(dir + "/err").find("--check-report " + dir + "/missing.md: No such file or directory") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("sweep: once its 15 settings at E = 64 are stored, where the paper's setting stands among them") {
  const std::string root = "build/test_report_sweep";
  fs::remove_all(root);
  // Pendulum at E = 64: final reward 10 n + eta's index; the paper's n50-eta0.1 (index 1) gives 501.
  ClaimInputs in = inputs();
  in.results_dir = root;
  auto write_grid = [&](double paper_setting) {
    for (int n : in.sweep_n)
      for (std::size_t i = 0; i < in.sweep_eta.size(); ++i)
        write_run_in(root, sweep_config("Pendulum-v1", n, in.sweep_eta[i], 64), 1,
                     n == 50 && i == 1 ? paper_setting : 10.0 * n + static_cast<double>(i));
  };
  const std::vector<ClaimCheck> checks;
  const std::vector<AblationCheck> ablations;
  const auto sweep = [&] { return render_block("sweep", {"Pendulum-v1"}, {checks, ablations, in}); };
  write_grid(501);
  CHECK(sweep().find("\n15 of 30 settings stored. At E = 64 the paper's setting (n50-eta0.1) gives 501; 3 of the other 14 "
                     "give more (the most: 504).\n") != std::string::npos);
  write_grid(600);
  CHECK(sweep().find("\n15 of 30 settings stored. At E = 64 the paper's setting (n50-eta0.1) gives 600; none of the other "
                     "14 gives more.\n") != std::string::npos);
  // One of the 15 missing: no reading.
  fs::remove_all(root + "/runs/" + sweep_config("Pendulum-v1", 10, "5", 64));
  CHECK(sweep().find("\n14 of 30 settings stored.\n") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("claims --latex: the article's tables, the report's cost, anchors and sweep blocks among them") {
  const std::string results = fixture(), dir = "build/test_report_latex";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string tex = dir + "/claims.tex";
  REQUIRE(micarl::testing::run_shell("build/micarl claims --results " + results + " " + kBest + " --latex " + tex +
                                     " >/dev/null 2>" + dir + "/err") == 0);
  const std::string written = micarl::testing::read_text(tex);
  for (const char* table : {"claimtable", "costtable", "anchortable", "sweeptable"}) {
    CAPTURE(table);
    CHECK(written.find("\\newcommand{\\" + std::string(table) + "}") != std::string::npos);
  }
  // These two take their caption, set inside the longtable above its first head.
  for (const char* table : {"ablationtable", "fanintable"}) {
    CAPTURE(table);
    const size_t at = written.find("\\newcommand{\\" + std::string(table) + "}[1]{");
    REQUIRE(at != std::string::npos);
    CHECK(written.find("\\caption{#1}\\\\\n\\toprule choice", at) < written.find("\\endfirsthead", at));
  }
  // The sweep table: each environment's grid as in the report, its two stored settings in CartPole's.
  const std::string sweep = written.substr(written.find("\\newcommand{\\sweeptable}"));
  CHECK(sweep.find(markdown_table_latex(rendered("sweep", {"CartPole-v1"}))) != std::string::npos);
  CHECK(sweep.find(markdown_table_latex(rendered("sweep", {"MountainCar-v0"}))) != std::string::npos);
  CHECK(sweep.find("0.1 & 500 & ") != std::string::npos);
  CHECK(sweep.find("2 of 30 settings stored.") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("anchors: the authors' code per seed and their repository's figure, beside the same configurations here") {
  CHECK(rendered("anchors", {}) ==
        "| CartPole-v1, n = 10, eta = 0.1 | seeds | final reward: mean ± std | per seed | final loss | final entropy | final KL "
        "(ours: summed over actions) | wall time per run: median (min–max) |\n"
        "|---|---|---|---|---|---|---|---|\n"
        "| the authors' code, run on this machine | 2 | 475 ± 25 | 500, 450 | 0.02 ± 0.01 | 0.65 ± 0.05 | 0.003 ± 0.001 | "
        "5.5 min (5.0 min–6.0 min) |\n"
        "| this package, `micarl-CartPole-v1-n10-eta0.1` | 5 | 403 ± 1.4 | 401, 402, 403, 404, 405 | 0.25 ± 0 | 0.5 ± 0 | "
        "0.125 ± 0 | 33 s (30 s–3.5 min) |\n"
        "\n"
        "| the authors' repository figure, final reward | MicaRL: figure | MicaRL: here | DQN: figure | DQN: here | A2C: figure "
        "| A2C: here |\n"
        "|---|---|---|---|---|---|---|\n"
        "| CartPole-v1 | 490 | 403 ± 1.4 | 420 | 200 ± 0 | 380 | – |\n");
  CHECK_THROWS_WITH_AS(rendered("anchors", {"x"}), "anchors takes no arguments (got 'x')", std::invalid_argument);
}

TEST_CASE("authors-runs: each configuration of their runs, its settings from the provenance, seeds in progress") {
  const std::string root = "build/test_report_authors";
  fs::remove_all(root);
  ClaimInputs in = inputs();
  in.results_dir = root;
  const std::vector<AblationCheck> none;
  const auto render = [&] { return render_block("authors-runs", {}, {{}, none, in}); };
  const std::string head =
      "| their code (`results/authors/`) | settings | seeds stored (of those planned) | iterations | final reward per seed | MountainCar: first "
      "iteration above -190 | wall time per run | CPU time per run | in progress |\n|---|---|---|---|---|---|---|---|---|\n";
  CHECK(render() == head + "| none stored yet (`make authors-runs`) | – | 0 | – | – | – | – | – | – |\n");
  const std::string dir = root + "/authors/authors-MountainCar-v0-n10-eta1";
  fs::create_directories(dir);
  for (const auto& [seed, learns_at] : {std::pair<int, int>{1, 0}, {11, 30}}) {
    std::ofstream f(dir + "/seed" + std::to_string(seed) + ".csv");
    f << "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds\n";
    for (int row = 1; row <= 40; ++row)
      f << row << "," << row * 10000 << "," << (learns_at && row >= learns_at ? -150 : -200) << ",nan,0.001,0.99,0.001,10,1.0\n";
    std::ofstream(dir + "/seed" + std::to_string(seed) + ".provenance")
        << "env_id = MountainCar-v0\nnb_add_neurone_per_iter = 10\neta = 1\nwall_seconds = " << 600 * seed
        << " (sum of the iterations' seconds column)\ncpu_seconds = 540 (this process's CPU time)\n";
  }
  std::ofstream(dir + "/seed100.checkpoint") << "x";
  // The seeds stored, beside those the registry's authors_plan gives the folder.
  const std::string stored = "| `authors-MountainCar-v0-n10-eta1` | `MountainCar-v0`, n = 10, eta = 1 | 1, 11 (of 1, 11, 100, 1001, 2999) | 40 | 1: -200; 11: -150 | "
                             "1: never; 11: 30 | 60.0 min (10.0 min–110.0 min) | 9.0 min (9.0 min–9.0 min) | ";
  CHECK(render() == head + stored + "seed 100 (a checkpoint) |\n");
  {
    ClaimInputs two = in;
    two.authors_seeds["authors-MountainCar-v0-n10-eta1"] = {1, 11};
    CHECK(render_block("authors-runs", {}, {{}, none, two}).find("| 1, 11 (all planned) | 40 |") != std::string::npos);
    two.authors_seeds.clear();  // a folder the plan does not name: its stored seeds alone
    CHECK(render_block("authors-runs", {}, {{}, none, two}).find("eta = 1 | 1, 11 | 40 |") != std::string::npos);
  }
  // A checkpoint with its run so far (the harness's seedK.progress): the iteration reached, the
  // last reward and, for MountainCar, the first iteration above -190; a checkpoint alone in its
  // folder gives the settings from its progress file.
  std::ofstream(dir + "/seed100.progress") << "env_id = MountainCar-v0\niterations_reached = 3\nreward = -200 -180 -199\n";
  std::ofstream(dir + "/seed7.checkpoint") << "x";
  std::ofstream(dir + "/seed7.progress") << "iterations_reached = 2\nreward = -200 -200\n";
  CHECK(render() == head + stored +
                        "seed 7 at iteration 2 (reward -200 at its last row, never above -190 so far); seed 100 at iteration 3 "
                        "(reward -199 at its last row, above -190 from iteration 2) |\n");
  {
    // A clone has the progress files and not the checkpoints (never committed): the same row.
    const std::string with_checkpoints = render();
    fs::remove(dir + "/seed7.checkpoint");
    fs::remove(dir + "/seed100.checkpoint");
    CHECK(render() == with_checkpoints);
    // A seed whose CSV is stored is not in progress, whatever the harness left beside it.
    std::ofstream(dir + "/seed11.progress") << "iterations_reached = 1\nreward = -200\n";
    std::ofstream(dir + "/seed11.checkpoint") << "x";
    CHECK(render() == with_checkpoints);
    fs::remove(dir + "/seed11.progress");
    fs::remove(dir + "/seed11.checkpoint");
  }
  const std::string alone = root + "/authors/authors-MountainCar-v0-n50-eta0.1";
  fs::create_directories(alone);
  std::ofstream(alone + "/seed1.checkpoint") << "x";
  std::ofstream(alone + "/seed1.progress")
      << "env_id = MountainCar-v0\nnb_add_neurone_per_iter = 50\neta = 0.1\niterations_reached = 1\nreward = nan\n";
  CHECK(render() == head + stored +
                        "seed 7 at iteration 2 (reward -200 at its last row, never above -190 so far); seed 100 at iteration 3 "
                        "(reward -199 at its last row, above -190 from iteration 2) |\n"
                        "| `authors-MountainCar-v0-n50-eta0.1` | `MountainCar-v0`, n = 50, eta = 0.1 | none (of 1, 11, 100) | – | – | – | – | – | "
                        "seed 1 at iteration 1 (reward nan at its last row, never above -190 so far) |\n");
  std::ofstream(alone + "/seed1.progress") << "iterations_reached = 2\nreward = -200\n";  // a damaged progress file
  CHECK_THROWS_WITH_AS(render(), (alone + "/seed1.progress: its reward list does not have iterations_reached numbers").c_str(),
                       ResultsFileError);
  fs::remove_all(alone);
  std::ofstream(dir + "/seed1.provenance") << "eta = 1\n";  // no env_id: a damaged provenance is an error, not a row
  CHECK_THROWS_WITH_AS(render(), (dir + "/seed1.provenance: no env_id").c_str(), ResultsFileError);
  fs::remove_all(root);
}

TEST_CASE("bench: a stored bench log's machine, load and figures, each with its ratio to the peak of the same run") {
  const std::string root = "build/test_report_bench";
  fs::remove_all(root);
  fs::create_directories(root + "/bench");
  ClaimInputs in = inputs();
  in.results_dir = root;
  const std::vector<AblationCheck> none;
  const auto render = [&](const std::vector<std::string>& args) { return render_block("bench", args, {{}, none, in}); };
  CHECK_THROWS_WITH_AS(render({"bench-x.log"}), (root + "/bench/bench-x.log: no such stored bench log (make bench-log)").c_str(),
                       ResultsFileError);
  std::ofstream(root + "/bench/bench-x.log") << "# source_commit = 0123456789abcdef\n# march = znver3\n# compiler = g++ 12\n"
                                                "# cpu = Test CPU, 2 cores\n# date = 2026-12-17T04:00:00Z\n"
                                                "# load_average_before = 0.01 0.2 0.3\n# other_processes_cpu = 0.00 of the other 1 core(s)\n"
                                                "bench: fma_peak_fp32 100 GFLOP/s\nbench: kernel_x 50 GFLOP/s\nbench: kernel_x_of_peak 0.5 x\n"
                                                "bench: micarl_train_gflops 25 GFLOP/s\nbench: micarl_train_of_peak 0.25 x\n"
                                                "bench: steps_per_second_CartPole-v1 1e+07 steps/s\nbench: sgemm 12.34567 GFLOP/s\n";
  const std::string head = "`results/bench/bench-x.log`: Test CPU, 2 cores, znver3 (g++ 12), commit 0123456, 2026-12-17T04:00:00Z; "
                           "load average before 0.01 0.2 0.3; other processes: 0.00 of the other 1 core(s).\n\n"
                           "| figure | value | unit | of the FP32 peak (same run) |\n|---|---|---|---|\n";
  CHECK(render({"bench-x.log"}) == head + "| `fma_peak_fp32` | 100 | GFLOP/s | – |\n| `kernel_x` | 50 | GFLOP/s | 0.5 |\n"
                                          "| `micarl_train_gflops` | 25 | GFLOP/s | 0.25 |\n"
                                          "| `steps_per_second_CartPole-v1` | 1e+07 | steps/s | – |\n"
                                          "| `sgemm` | 12.35 | GFLOP/s | 0.1235 |\n");  // its ratio from the log's peak
  CHECK(render({"bench-x.log", "micarl_train_gflops"}) == head + "| `micarl_train_gflops` | 25 | GFLOP/s | 0.25 |\n");
  CHECK_THROWS_WITH_AS(render({"bench-x.log", "nothing"}), (root + "/bench/bench-x.log: no figure nothing").c_str(), ResultsFileError);

  // bench-targets: each target judged on the stored figure, no verdict typed by hand.
  const auto targets = [&](const std::vector<std::string>& args) { return render_block("bench-targets", args, {{}, none, in}); };
  const std::string about = head.substr(0, head.find("| figure"));
  CHECK(targets({"bench-x.log", "kernel_x_of_peak", "<", "1", "kernel_x_of_peak", "<", "0.5", "kernel_x_of_peak", "<=", "0.5"}) ==
        about + "| figure | target | value | met |\n|---|---|---|---|\n| `kernel_x_of_peak` | < 1 x | 0.5 x | **met** |\n"
                "| `kernel_x_of_peak` | < 0.5 x | 0.5 x | **not met** |\n| `kernel_x_of_peak` | <= 0.5 x | 0.5 x | **met** |\n");
  CHECK_THROWS_WITH_AS(targets({"bench-x.log", "nothing", "<", "1"}), (root + "/bench/bench-x.log: no figure nothing").c_str(),
                       ResultsFileError);
  CHECK(targets({"bench-x.log", "kernel_x_of_peak", ">=", "0.5", "kernel_x_of_peak", ">", "0.5"}) ==
        about + "| figure | target | value | met |\n|---|---|---|---|\n| `kernel_x_of_peak` | >= 0.5 x | 0.5 x | **met** |\n"
                "| `kernel_x_of_peak` | > 0.5 x | 0.5 x | **not met** |\n");
  CHECK_THROWS_AS(targets({"bench-x.log", "kernel_x_of_peak", "=", "1"}), std::invalid_argument);
  CHECK_THROWS_AS(targets({"bench-x.log", "kernel_x_of_peak", "<"}), std::invalid_argument);
  CHECK_THROWS_WITH_AS(targets({"bench-x.log", "kernel_x_of_peak", "<", "one"}),
                       "bench-targets: the limit 'one' is not a number", std::invalid_argument);
  fs::remove_all(root);
}

TEST_CASE("ablations: the table of results/claims.md's second part; an error without --ablation") {
  ClaimInputs in = inputs();
  in.ablations = {"micarl-CartPole-v1-n10-eta0.1:E65"};
  const auto checks = evaluate_claims(in);
  const auto ablations = evaluate_ablations(in);
  const std::string table = render_block("ablations", {}, {checks, ablations, in});
  CHECK(table.rfind("| choice | configuration | final reward | final loss | final entropy | wall time per run | verdict |\n"
                    "|---|---|---|---|---|---|---|\n| ", 0) == 0);
  CHECK(table.find("| micarl-CartPole-v1-n10-eta0.1 |") != std::string::npos);
  CHECK(table.find("| **not run** |\n") != std::string::npos);  // the variant is not stored
  CHECK(claims_markdown(checks, ablations).find(table) != std::string::npos);
  CHECK_THROWS_WITH_AS(rendered("ablations", {}), "ablations: no --ablation given to claims", std::invalid_argument);
}

TEST_CASE("ablations' wall time: each side's mean from the provenance, a ratio only between builds of one instruction set") {
  const std::string root = "build/test_report_fan", base = "micarl-CartPole-v1-n10-eta0.1", variant = base + "-fan10";
  fs::remove_all(root);
  const auto provenance = [&](const std::string& config, int seed, const std::string& isa, double wall) {
    std::ofstream(root + "/runs/" + config + "/seed" + std::to_string(seed) + ".provenance")
        << "isa = x86-64+" << isa << "\nwall_seconds = " << wall << "\n";
  };
  for (int seed = 1; seed <= 5; ++seed) {
    write_run_in(root, base, seed, 400 + seed);
    write_run_in(root, variant, seed, 390 + seed);
    provenance(base, seed, "fma+avx2+avx512f+avx512bw", 120);
    provenance(variant, seed, "fma+avx2", 27 + seed);  // mean 30 s
  }
  ClaimInputs in = inputs();
  in.results_dir = root;
  in.ablations = {base + ":fan10", base + ":E65"};
  in.fan_in_pairs = {base + ":fan10"};
  // The fan-in's M comes from the variant's configuration, not from its name: 12 here, not 10.
  in.config_dir = root + "/configs";
  fs::create_directories(in.config_dir);
  std::ofstream(in.config_dir + "/" + variant + ".ini") << "# a fan-in variant\nalgo = micarl\nfan-in = 12      # all|M\n";
  const auto checks = evaluate_claims(in);
  auto ablations = evaluate_ablations(in);
  REQUIRE(ablations.size() == 2);
  CHECK(ablations[0].fan_in);
  CHECK_FALSE(ablations[1].fan_in);
  CHECK(ablations[0].choice == "`--fan-in 12` (a new block reads the inputs and the last 12 units) against the full cascade");
  CHECK(ablations[0].wall_time == "0.5 vs 2.0 min (AVX2 against AVX-512 builds: not like for like)");
  CHECK(ablations[1].wall_time == "–");  // E65 not stored
  // `ablations fan`: only the fan-in pairs.
  const std::string fan = render_block("ablations", {"fan"}, {checks, ablations, in});
  CHECK(fan.find("--fan-in 12") != std::string::npos);
  CHECK(fan.find("E = 65") == std::string::npos);
  CHECK_THROWS_AS(render_block("ablations", {"zzz"}, {checks, ablations, in}), std::invalid_argument);
  // Both sides on one instruction set: their ratio.
  for (int seed = 1; seed <= 5; ++seed) provenance(base, seed, "fma+avx2", 66);
  ablations = evaluate_ablations(in);
  CHECK(ablations[0].wall_time == "0.5 vs 1.1 min: 0.45 times");
  // A fan-in pair whose configuration is gone: a clear error, not a guess from its name.
  fs::remove(in.config_dir + "/" + variant + ".ini");
  const std::string missing = "configuration build/test_report_fan/configs/" + variant + ".ini is missing";
  CHECK_THROWS_WITH_AS(evaluate_ablations(in), doctest::Contains(missing.c_str()), std::invalid_argument);
  fs::remove_all(root);
}

TEST_CASE("status: the runs outside the grid without eval_end, and the later seeds of make runs that are stored") {
  const std::string root = "build/test_report_status";
  fs::remove_all(root);
  ClaimInputs in = inputs();
  in.results_dir = root;
  const std::vector<AblationCheck> none;
  const auto render = [&] { return render_block("status", {}, {{}, none, in}); };
  // One header line is all the block reads.
  const auto write = [&](const std::string& config, int seed, bool with_eval_end) {
    fs::create_directories(root + "/runs/" + config);
    std::ofstream(root + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv")
        << RunLog::header(config.rfind("dqn", 0) == 0 ? RunSchema::baseline : RunSchema::micarl, with_eval_end) << "\n";
  };
  fs::create_directories(root + "/runs");
  CHECK(render() == "Of the 0 runs stored outside the grid, 0 have no `eval_end` column (`make eval-end` runs them again). "
                    "Of the 100 runs of seeds 6-10 of `make runs` (20 configurations), 0 are stored.\n");
  write("micarl-CartPole-v1-n10-eta0.1", 1, true);
  write("micarl-CartPole-v1-n10-eta0.1", 2, false);
  write("sweep/micarl-CartPole-v1-n10-eta0.1-E64", 1, false);  // the grid: not counted
  write("dqn-CartPole-v1", 6, true);                            // a later seed of make runs
  write("micarl-Acrobot-v1-n10-eta1", 7, true);                 // one of Fig. 5's n, a later seed
  write("micarl-CartPole-v1-n10-eta0.1-envs1", 6, false);      // an ablation: not make runs' seed 6
  CHECK(render() == "Of the 5 runs stored outside the grid, 2 have no `eval_end` column (`make eval-end` runs them again). "
                    "Of the 100 runs of seeds 6-10 of `make runs` (20 configurations), 2 are stored.\n");
  fs::remove(root + "/runs/micarl-CartPole-v1-n10-eta0.1-envs1/seed6.csv");
  write("micarl-Acrobot-v1-n10-eta1", 8, true);
  CHECK(render() == "Of the 5 runs stored outside the grid, 1 has no `eval_end` column (`make eval-end` runs it again). "
                    "Of the 100 runs of seeds 6-10 of `make runs` (20 configurations), 3 are stored.\n");
  CHECK_THROWS_WITH_AS(render_block("status", {"x"}, {{}, none, in}), "status takes no arguments (got 'x')", std::invalid_argument);
  fs::remove_all(root);
}

TEST_CASE("changes: like-for-like verdicts beside the other protocols', and the verdicts ten seeds change") {
  const ClaimInputs in = inputs();
  const std::vector<AblationCheck> none;
  const auto check = [](const std::string& claim, const std::string& what, const std::string& verdict,
                        const std::string& verdict10 = "not run (seeds 6-10 not stored)") {
    ClaimCheck c;
    c.claim = claim;
    c.what = what;
    c.verdict = verdict;
    c.verdict10 = verdict10;
    return c;
  };
  const std::vector<ClaimCheck> checks = {
      check("C1", "X: A above B (the paper's curves: ...)", "holds", "holds"),
      check("C1", "X: A above B (like for like: eval_end, ...)", "inconclusive at 5 seeds (6 seeds would decide it)",
            "does not hold"),
      check("C2", "Y: A steadier than B (the paper's curves: ...)", "does not hold"),
      check("C2", "Y: A steadier than B (each one's evaluation reward, its own protocol)", "does not hold"),
      check("C2", "Y: A steadier than B (like for like: eval_end, ...)", "does not hold"),
      check("C2", "Y: B falls back (eval_end)", "not run"),
      check("C2", "Y: B falls back", "holds"),
      check("C3", "Z: learns nothing", "inconclusive at 5 seeds", "as at seeds 1-5 (one seed)"),
      check("L", "W: longer", "holds", "holds"),
  };
  const std::string protocol = render_block("changes", {"protocol"}, {checks, none, in});
  CHECK(protocol ==
        "| claim | statement | on the paper's curves | on each one's own evaluation reward | like for like (eval_end) | changed |\n"
        "|---|---|---|---|---|---|\n"
        "| C1 | X: A above B | holds | – | inconclusive | **yes** |\n"
        "| C2 | Y: A steadier than B | does not hold | does not hold | does not hold | no |\n"
        "| C2 | Y: B falls back | – | holds | not run | – |\n"
        "\n2 of the 3 like-for-like checks are made; 1 of them gives another verdict than the same statement on the paper's "
        "curves or on each one's own evaluation reward.\n");
  // At seeds 1-10: C1's like-for-like check changes kind, C1's first does not; the grid's and the
  // longer runs' (no seeds 6-10) are not counted.
  CHECK(render_block("changes", {"seeds"}, {checks, none, in}) ==
        "| claim | statement | at seeds 1-5 | at seeds 1-10 |\n|---|---|---|---|\n"
        "| C1 | X: A above B (like for like: eval_end, ...) | **inconclusive at 5 seeds (6 seeds would decide it)** | **does not hold** |\n"
        "\n2 checks are made at seeds 1-10; 1 of them changes its verdict (above).\n");
  const std::vector<ClaimCheck> five = {checks[2], checks[3]};
  CHECK(render_block("changes", {"seeds"}, {five, none, in}) == "No check is made at seeds 1-10 yet (seeds 6-10 are not all stored).\n");
  CHECK(render_block("changes", {"protocol"}, {five, none, in}) ==
        "| claim | statement | on the paper's curves | on each one's own evaluation reward | like for like (eval_end) | changed |\n"
        "|---|---|---|---|---|---|\n\n0 of the 0 like-for-like checks are made (their runs have no eval_end column yet).\n");
  CHECK_THROWS_WITH_AS(render_block("changes", {}, {checks, none, in}), "changes takes protocol or seeds (changes protocol)",
                       std::invalid_argument);
}
