// Text for the generated LaTeX fragments of paper/ (the verdict and final-value tables): the
// report's plain text with LaTeX's special characters escaped, and the two bits of Markdown the
// report uses, **bold** and `code`, turned into \textbf and \texttt.
#pragma once
#include <string>

namespace micarl {

std::string latex_text(const std::string& markdown);

}  // namespace micarl
