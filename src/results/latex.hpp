// Text for the generated LaTeX fragments of paper/ (the verdict and final-value tables): the
// report's plain text with LaTeX's special characters escaped, and the two bits of Markdown the
// report uses, **bold** and `code`, turned into \textbf and \texttt.
#pragma once
#include <string>

namespace micarl {

std::string latex_text(const std::string& markdown);

// The Markdown of a generated block of the report (tables of "| a | b |" lines with the rule
// under their header, and lines of text) as LaTeX: each table a longtable (booktabs) of equal
// raggedright columns (it needs the array package), each line of text a line.
std::string markdown_table_latex(const std::string& markdown);

}  // namespace micarl
