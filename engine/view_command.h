// `rsym view OUT.h5 -o view.html`: one self-contained HTML page (plain WebGL, no network, no
// other file) to look at a results file interactively: the processed mesh with orbit, zoom and
// reset; slippability in `rsym render`'s colours with a log-scale threshold slider that
// reclassifies the samples in the page from /slippage/eigenvalues; a click on a vertex shows
// the SFE distance from it (/sfe/embedding, paper Fig. 5) and marks its images
// (/discrete/pairs); a map selector colours the samples of one map's pairs. Controls and the
// page's self-test (view.html?selftest=1): docs/VIEWER.md.
//
// The page is engine/view_page.html, compiled in (CMake generates view_page_text.cpp); the
// results go into it as base64 strings of little-endian typed arrays.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rsym {

class ResultFileReader;

struct ViewCommand {
  std::string results_path;  // rsym results file (.h5)
  std::string output_path;   // the HTML page (written to a unique temporary, then renamed)
  int scale = 0;             // --scale: the scale read from a file of several
  CLI::App* command = nullptr;
};

// Registers the `view` subcommand on `app`, bound to `view` (which must outlive parsing).
void add_view_command(CLI::App& app, ViewCommand& view);

// Writes the page (io/output_file.h: a temporary renamed when complete) and prints one summary
// line. Returns an exit code (engine/exit_codes.h): 3 for a missing or malformed results file
// or an output that is the results file, 4 when the page cannot be written, 130 when
// interrupted (nothing left behind).
int run_view_command(const ViewCommand& view);

// The page for `file`: engine/view_page.html with the file's data inserted. Throws
// InvalidInputException "FILE: problem" for a missing or malformed dataset.
std::string view_page(const ResultFileReader& file);

// The text of engine/view_page.html (generated at build time).
extern const char* const kViewPageTemplate;

}  // namespace rsym
