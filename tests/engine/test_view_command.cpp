// `rsym view` on a hand-made results file with only a mesh, samples and slippage (no pairs,
// no SFE): the page is written whole (tmp + rename) with the data in place of the template's
// marker, the stored threshold exactly, the name escaped for a <script>; a missing results
// file, an unwritable output and -o naming the results file give the documented exit codes and
// leave nothing behind.
// The page itself runs in a browser in tests/tools/test_view.sh.
#include <catch2/catch.hpp>

#include <filesystem>

#include "engine/exit_codes.h"
#include "engine/view_command.h"
#include "io/result_file.h"
#include "io/result_reader.h"
#include "tests/support/run_command.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

// No temporary of `final_path` (FINAL.tmp*) is left in its directory.
bool no_temporary_left(const fs::path& final_path) {
  if (!fs::exists(final_path.parent_path())) return true;
  for (const auto& entry : fs::directory_iterator(final_path.parent_path()))
    if (entry.path().filename().string().rfind(final_path.filename().string() + ".tmp", 0) == 0) return false;
  return true;
}

// A tetrahedron, every vertex a sample, two eigenvalue columns per sample.
void write_tetrahedron(const std::string& path, const std::string& input_path, double threshold) {
  TriangleMesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  mesh.faces.resize(4, 3);
  mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  ResultHeader header;
  header.rsym_version = "9.9.9";
  header.created_utc = "2026-12-13T10:00:00Z";
  header.input_path = input_path;
  header.input_sha256 = std::string(64, 'a');
  header.parameters_json = "{}";
  ResultFileWriter writer(path);
  writer.write_header(header);
  writer.write_mesh(mesh, {0, 1, 2, 3}, {0, 1, 2, 3});
  writer.write_samples({0, 1, 2, 3}, std::vector<double>(24, 0.0));
  Eigen::MatrixXd eigenvalues(4, 2);
  eigenvalues << 1e-9, 1e-3, 1e-6, 0.5, 0.2, 0.3, 0.4, 0.9;
  const std::vector<std::uint8_t> classes = {2, 1, 0, 0};
  const std::vector<int> disk_size(4, 10);
  const std::vector<double> mean_eigenvalue(4, 1.0);
  SlippageRecord slippage;
  slippage.eigenvalues = &eigenvalues;
  slippage.slippability = &classes;
  slippage.disk_size = &disk_size;
  slippage.mean_eigenvalue = &mean_eigenvalue;
  slippage.threshold = threshold;
  writer.write_slippage(slippage);
  writer.commit();
}

CommandResult run_view(const fs::path& results, const fs::path& out) {
  return run_command(rsym_binary() + " view " + results.string() + " -o " + out.string(),
                     results.parent_path() / "run");
}

}  // namespace

TEST_CASE("view: the page of a file without pairs or SFE", "[view]") {
  const fs::path dir = fresh_directory("view-page");
  const fs::path results = dir / "tetra.h5";
  write_tetrahedron(results.string(), "dir/a<b>&\"c.off", 0.1);
  const fs::path page_path = dir / "view.html";
  const CommandResult r = run_view(results, page_path);
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK(r.out.find("4 vertices, 4 faces, 4 samples") != std::string::npos);
  CHECK(no_temporary_left(page_path));
  const std::string page = read_text(page_path);
  CHECK(page.find("/*@RSYM_DATA@*/") == std::string::npos);
  CHECK(page.find("const RSYM_DATA = {") != std::string::npos);
  CHECK(page.find("threshold: 0.10000000000000001,") != std::string::npos);
  // The input's file name, with <, > and & escaped (no "</script>" can end the data early).
  CHECK(page.find("name: \"a\\u003cb\\u003e\\u0026\\\"c.off\",") != std::string::npos);
  CHECK(page.find("embeddingColumns: 0,") != std::string::npos);
  CHECK(page.find("pairs: \"\",") != std::string::npos);
  CHECK(page.find("maps: \"\"\n") != std::string::npos);
  // 4 vertices x 3 float32 = 48 bytes = 64 base64 characters; 4 x 3 float64 eigenvalues
  // (NaN in the missing third column) = 96 bytes = 128 characters.
  const auto field_length = [&](const std::string& name) {
    const std::size_t begin = page.find(name + ": \"") + name.size() + 3;
    return page.find('"', begin) - begin;
  };
  CHECK(field_length("vertices") == 64);
  CHECK(field_length("faces") == 64);
  CHECK(field_length("eigenvalues") == 128);
  // The same bytes as the API.
  CHECK(page == view_page(ResultFileReader(results.string())));
}

TEST_CASE("view: a missing results file, an unwritable page, -o = the results file", "[view]") {
  const fs::path dir = fresh_directory("view-errors");
  const CommandResult missing = run_view(dir / "none.h5", dir / "none.html");
  CHECK(missing.exit_code == kExitInvalidInput);
  CHECK(missing.err.find("none.h5") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "none.html"));
  const fs::path results = dir / "tetra.h5";
  write_tetrahedron(results.string(), "tetra.off", 0.1);
  const fs::path unwritable = dir / "no-such-dir" / "view.html";
  const CommandResult r = run_view(results, unwritable);
  CHECK(r.exit_code == kExitOutputFailed);
  CHECK(r.err.find("view.html") != std::string::npos);
  CHECK(no_temporary_left(unwritable));
  // -o naming the results file itself is refused before anything is written.
  const CommandResult same = run_view(results, results);
  CHECK(same.exit_code == kExitInvalidInput);
  CHECK(no_temporary_left(results));
  CHECK(ResultFileReader(results.string()).samples().vertex.size() == 4);
}
