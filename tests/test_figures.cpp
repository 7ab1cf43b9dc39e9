// The figures as printed: every text of figures/*.pdf at the article's figure size at least
// (7 pt: figures/common.gp's pdf_points), the article including them at their own width
// (tests/figure_text_size.sh). Negative control: a figure drawn at pdfcairo's default fontscale
// (0.5, what the PDFs had before common.gp set 1) fails the check.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using namespace micarl::testing;

TEST_CASE("figures: every text of the committed PDFs prints at 7 pt at least; pdfcairo's default half size fails") {
  REQUIRE(run_shell("tests/figure_text_size.sh > build/test_figure_text.out 2>&1") == 0);

  const std::string dir = "build/test_figure_text";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* scale : {"1", "0.5"}) {
    const std::string pdf = dir + "/scale" + scale + ".pdf";
    const std::string script = dir + "/scale" + scale + ".gp";
    std::ofstream(script) << "set terminal pdfcairo size 6.6in,2in font 'Sans,7' fontscale " << scale << " noenhanced\n"
                          << "set output '" << pdf << "'\nset title 'a title'\nplot x title 'a key'\n";
    REQUIRE(run_shell("gnuplot " + script + " 2>/dev/null") == 0);
    if (std::string(scale) == "0.5") {
      CHECK(run_shell("tests/figure_text_size.sh " + dir + " > " + dir + ".out 2>&1") != 0);
      const std::string out = read_text(dir + ".out");
      CHECK(out.find(pdf + ": title") != std::string::npos);
      CHECK(out.find("scale1.pdf") == std::string::npos);  // the 7-point figure is not named
    } else {
      CHECK(run_shell("tests/figure_text_size.sh " + dir + " > " + dir + ".out 2>&1") == 0);
    }
  }
}
