#include "latex.hpp"

namespace micarl {

std::string latex_text(const std::string& markdown) {
  std::string out;
  bool bold = false, code = false;
  for (size_t k = 0; k < markdown.size(); ++k) {
    const char c = markdown[k];
    if (c == '*' && k + 1 < markdown.size() && markdown[k + 1] == '*') {
      out += bold ? "}" : "\\textbf{";
      bold = !bold;
      ++k;
      continue;
    }
    if (c == '`') {
      out += code ? "}" : "\\texttt{";
      code = !code;
      continue;
    }
    switch (c) {
      case '\\': out += "\\textbackslash{}"; break;
      case '&': case '%': case '$': case '#': case '_': case '{': case '}': out += std::string("\\") + c; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '|': out += "\\textbar{}"; break;
      case '<': out += "\\textless{}"; break;
      case '>': out += "\\textgreater{}"; break;
      default: out += c;
    }
  }
  if (bold) out += "}";
  if (code) out += "}";
  return out;
}

}  // namespace micarl
