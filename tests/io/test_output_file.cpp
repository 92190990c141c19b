// io/output_file.h: unique temporaries, commit and discard, the signal-time registry, and the
// output-is-an-input check.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "io/output_file.h"
#include "kernels/errors.h"
#include "tests/support/run_command.h"

using namespace rsym;
namespace fs = std::filesystem;

TEST_CASE("temporaries are unique per file and process and live in the final file's directory", "[io][output]") {
  const fs::path dir = rsym::testing::fresh_directory("output_file_names");
  const std::string final_path = (dir / "out.h5").string();
  const std::string a = unique_temporary_path(final_path), b = unique_temporary_path(final_path);
  CHECK(a != b);
  CHECK(a.rfind(final_path + ".tmp." + std::to_string(::getpid()) + ".", 0) == 0);
  CHECK(fs::path(a).parent_path() == dir);
}

TEST_CASE("a TemporaryOutput is renamed by commit and removed otherwise, and is pending meanwhile", "[io][output]") {
  const fs::path dir = rsym::testing::fresh_directory("output_file_commit");
  const std::string final_path = (dir / "report.csv").string();
  std::string kept;
  {
    TemporaryOutput tmp(final_path);
    std::ofstream(tmp.path()) << "a,b\n";
    REQUIRE(pending_output_name() != nullptr);
    CHECK(std::string(pending_output_name()) == final_path);
    kept = tmp.path();
  }
  CHECK_FALSE(fs::exists(kept));  // abandoned
  CHECK_FALSE(fs::exists(final_path));
  {
    TemporaryOutput tmp(final_path);
    std::ofstream(tmp.path()) << "a,b\n";
    tmp.commit();
    CHECK_FALSE(fs::exists(tmp.path()));
  }
  CHECK(fs::file_size(final_path) == 4);
  CHECK(pending_output_name() == nullptr);
  // What a signal handler does: every pending temporary goes.
  TemporaryOutput tmp(final_path);
  std::ofstream(tmp.path()) << "x";
  remove_pending_temporaries();
  CHECK_FALSE(fs::exists(tmp.path()));
}

TEST_CASE("an output naming an input (path, spelling or link) is refused", "[io][output]") {
  const fs::path dir = rsym::testing::fresh_directory("output_file_same");
  const fs::path input = dir / "mesh.off";
  std::ofstream(input) << "OFF\n";
  fs::create_symlink(input, dir / "link.off");
  for (const fs::path& output : {input, dir / "." / "mesh.off", dir / "link.off"})
    CHECK_THROWS_AS(check_output_is_not_input(output.string(), {"builtin:cube", input.string()}), InvalidInputException);
  CHECK_NOTHROW(check_output_is_not_input((dir / "out.h5").string(), {input.string(), "builtin:cube"}));
}
