// The generated blocks of the report (REPRODUCE.md): numbers written by `micarl claims` from the
// stored results, never typed by hand.
//
// A block is the lines between two marker lines of a Markdown file:
//
//     <!-- begin generated: KIND ARG... -->
//     (anything: replaced)
//     <!-- end generated -->
//
// `claims --report FILE` replaces every block's lines with what KIND renders from the stored
// results (the marker lines and every byte outside the blocks stay), and `claims --check-report
// FILE` says which blocks differ from that, writing nothing. The kinds:
//
//   summary                the verdict counts of results/claims.md, as one line;
//   verdicts CLAIM...      the rows of those claims' checks (C1 C3 ...): statement, criterion,
//                          measured and verdict at seeds 1-5, verdict at seeds 1-10;
//   coverage               how often each interval covers at five seeds (seed_statistics'
//                          coverage_study, a fixed stream), a table and its legend;
//   final-values CONFIG... a row per configuration: the final reward (mean ± std over its stored
//                          seeds, and per seed), evaluation reward, loss, entropy and KL;
//   sweep ENV              the grid of `make sweep` for one environment: seed 1's final reward per
//                          eta (rows) and n, E (columns);
//   cost                   the wall time of the stored runs per class of runs, from their
//                          provenance files (median, range and total), and the CPUs they ran on;
//   ablations              the package's own choices against the authors' (claims --ablation);
//   anchors                the authors' numbers (RESULTS/anchors) beside the same configurations
//                          here: their code's seeds, their repository's figures.
//
// A marker that is malformed, unmatched or nested, an unknown KIND or a bad argument throws
// std::invalid_argument naming FILE:LINE.
#pragma once
#include <string>
#include <vector>

#include "results/claims.hpp"

namespace micarl {

// What the blocks are rendered from: the evaluated checks and ablations of `claims`, and where
// the stored runs are (inputs.results_dir, inputs.seeds).
struct ReportSources {
  const std::vector<ClaimCheck>& checks;
  const std::vector<AblationCheck>& ablations;
  const ClaimInputs& inputs;
  std::string coverage = "";  // coverage_markdown(coverage_study()), for the coverage block
};

// A Markdown file cut at its markers: plain text (outside the blocks, and the marker lines
// themselves) and blocks (their current lines).
struct ReportPart {
  std::string text;               // the bytes, as stored
  bool block = false;             // the lines of a generated block
  std::string kind;               // a block's KIND and its ARGs
  std::vector<std::string> args;
  int line = 0;                   // a block's begin marker's line number (from 1)
  std::string name() const;       // "KIND ARG...", as messages quote it
};
struct Report {
  std::string file;               // as messages name it
  std::vector<ReportPart> parts;  // their texts joined give the file back
};

// Cuts TEXT (the content of FILE) at its markers; checks the markers and the kinds.
Report parse_report(const std::string& file, const std::string& text);

// The lines of one block (each ending with a newline). Throws std::invalid_argument for a bad
// argument, ResultsFileError for a malformed stored file.
std::string render_block(const std::string& kind, const std::vector<std::string>& args, const ReportSources& sources);

// The report with every block rendered anew; `stale` (if given) receives the name() of each
// block whose stored lines differ from the new ones. Errors name FILE:LINE of the block.
std::string render_report(const Report& report, const ReportSources& sources, std::vector<std::string>* stale = nullptr);

// The content of FILE; throws std::invalid_argument("OPTION FILE: REASON") when it cannot be read.
std::string read_report_file(const std::string& option, const std::string& path);

// "FILE: SUBJECT is not what the stored results give (run REMEDY)", what --check-report prints for
// a stale block (SUBJECT "the generated block 'KIND ARG...'"), a stale --out file (make claims
// rewrites both) or a stale --latex file (make paper rewrites it).
std::string stale_line(const std::string& file, const std::string& subject, const std::string& remedy = "make claims");

}  // namespace micarl
