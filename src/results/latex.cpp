#include "results/latex.hpp"

#include <cctype>
#include <cstdio>
#include <sstream>
#include <vector>

namespace micarl {

namespace {

// Whether the word at `at` is a unit of time or size (s, ms, min, h, MB, GB) standing alone.
bool unit_follows(const std::string& text, size_t at) {
  for (const char* unit : {"ms", "min", "s", "h", "MB", "GB"}) {
    const size_t n = std::char_traits<char>::length(unit);
    if (text.compare(at, n, unit) == 0 && (at + n == text.size() || !std::isalnum(static_cast<unsigned char>(text[at + n]))))
      return true;
  }
  return false;
}

}  // namespace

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
    if (markdown.compare(k, 3, "\xE2\x80\x93") == 0) {  // an en dash ("42.4 min–47.2 min"): a line may break after it
      out += "\xE2\x80\x93\\allowbreak{}";
      k += 2;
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
      // A path or a list of seeds in a narrow cell ("results/runs/.../seed{6,7,8}.csv") may break
      // after a slash or a comma (TeX breaks neither by itself, so a long one ran into the margin).
      // "15.5 min", "2 s": a number and its unit on one line (a non-breaking space).
      case ' ': out += k > 0 && std::isdigit(static_cast<unsigned char>(markdown[k - 1])) && unit_follows(markdown, k + 1) ? "~" : " "; break;
      case '/': case ',': out += std::string(1, c) + (k + 1 < markdown.size() && markdown[k + 1] != ' ' ? "\\allowbreak{}" : ""); break;
      // "--envs 1": two hyphens, not the en dash ligature (which the T1 typewriter font has too).
      case '-': out += k + 1 < markdown.size() && markdown[k + 1] == '-' ? "-{}" : "-"; break;
      default: out += c;
    }
  }
  if (bold) out += "}";
  if (code) out += "}";
  return out;
}

}  // namespace micarl

namespace micarl {

namespace {

// One table's rows (cells already LaTeX) as a longtable of equal raggedright columns.
std::string longtable(const std::vector<std::vector<std::string>>& rows) {
  // The first column (names) a quarter of the line, the others share the rest; each less its padding.
  const size_t columns = rows.front().size();
  const auto column = [](double share) {
    char spec[96];
    std::snprintf(spec, sizeof spec, ">{\\raggedright\\arraybackslash}p{\\dimexpr %.3f\\linewidth-2\\tabcolsep\\relax}", share);
    return std::string(spec);
  };
  std::string tex = "\\begin{longtable}{@{}";
  if (columns == 1) tex += column(1.0);
  for (size_t k = 0; columns > 1 && k < columns; ++k) tex += column(k == 0 ? 0.25 : 0.75 / static_cast<double>(columns - 1));
  tex += "@{}}\n\\toprule ";
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t k = 0; k < rows[r].size(); ++k) tex += (k ? " & " : "") + rows[r][k];
    tex += r == 0 ? " \\\\ \\midrule\\endhead\n" : " \\\\\n";
  }
  return tex + "\\bottomrule\n\\end{longtable}\n";
}

// A markdown cell's text with its escaped bars ("\|", an absolute value) as plain ones.
std::string unescaped_bars(std::string text) {
  for (size_t at = text.find("\\|"); at != std::string::npos; at = text.find("\\|", at + 1)) text.erase(at, 1);
  return text;
}

// The cells of "| a | b |" (a cell's own text never holds " | "; its bars are escaped, "\|").
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  const std::string inner = line.substr(2, line.size() >= 4 ? line.size() - 4 : 0);
  for (size_t from = 0;;) {
    const size_t bar = inner.find(" | ", from);
    cells.push_back(latex_text(unescaped_bars(inner.substr(from, bar == std::string::npos ? std::string::npos : bar - from))));
    if (bar == std::string::npos) return cells;
    from = bar + 3;
  }
}

}  // namespace

std::string markdown_table_latex(const std::string& markdown) {
  std::string tex;
  std::vector<std::vector<std::string>> rows;  // the table being read
  const auto flush = [&] {
    if (!rows.empty()) tex += longtable(rows);
    rows.clear();
  };
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("|---", 0) == 0) continue;  // the rule under a header
    if (line.rfind("| ", 0) == 0) {
      rows.push_back(cells_of(line));
      continue;
    }
    flush();
    if (!line.empty()) tex += latex_text(line) + "\n";
  }
  flush();
  return tex;
}

}  // namespace micarl
