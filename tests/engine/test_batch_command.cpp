// `rsym batch` and `rsym merge` end to end on small generated meshes: a broken shape is
// recorded and the rest finish; --resume skips up-to-date shapes and redoes changed ones; a
// kill -9 followed by --resume loses and duplicates nothing; shards merge into the unsharded
// set; --only filters; a bad manifest is one line naming the file and line, exit 3.
// summary.ndjson is checked with Python's json module (independent of rsym's writer), results
// files and the index's external links with the HDF5 library.
#include <algorithm>
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include "engine/exit_codes.h"
#include "engine/shape_state.h"
#include "io/hdf5_file.h"
#include "io/result_reader.h"
#include "kernels/shape_generators.h"
#include "tests/support/mesh_files.h"
#include "tests/support/run_command.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

// Meshes of 800-1500 vertices (well under a second each) and a truncated OFF file.
struct Dataset {
  fs::path dir;
  std::vector<std::string> good;  // "set/shape" of the readable shapes, manifest order
  fs::path manifest;
};

// `shapes` readable shapes alternating sphere / torus in sets "spheres" / "tori", plus
// "broken/truncated" when with_broken; `extra` is appended to the line of the first shape.
Dataset make_dataset(const std::string& name, int shapes, bool with_broken, const std::string& extra = "") {
  Dataset data;
  data.dir = fresh_directory(name);
  fs::create_directories(data.dir / "meshes");
  std::ostringstream manifest;
  manifest << "# set shape mesh truth_format truth_files [key=value ...]\n\n";
  for (int i = 0; i < shapes; ++i) {
    const bool sphere = i % 2 == 0;
    const std::string set = sphere ? "spheres" : "tori", shape = "s" + std::to_string(i);
    const TriangleMesh mesh = sphere ? icosphere(1.0, 800 + 100 * i) : torus(1.0, 0.35, 900 + 100 * i);
    write_off(data.dir / "meshes" / (shape + ".off"), mesh);
    manifest << set << ' ' << shape << " meshes/" << shape << ".off "
             << (sphere ? "- -" : "involution truth/" + shape + ".sym.txt") << (i == 0 ? " " + extra : "")
             << '\n';
    data.good.push_back(set + "/" + shape);
  }
  if (with_broken) {
    std::ofstream(data.dir / "meshes" / "truncated.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
    manifest << "broken truncated meshes/truncated.off - -  # the file ends early\n";
  }
  data.manifest = data.dir / "datasets.txt";
  std::ofstream(data.manifest) << manifest.str();
  return data;
}

CommandResult run_rsym(const std::string& arguments, const fs::path& scratch) {
  return run_command(rsym_binary() + " " + arguments, scratch);
}

std::string batch_arguments(const Dataset& data, const fs::path& results, const std::string& more = "") {
  return "batch " + data.manifest.string() + " -o " + results.string() + " " + more;
}

struct Record {
  std::string status, output, error;
};

// summary.ndjson read by Python's json module: every line must parse and name a shape once.
std::map<std::string, Record> read_summary(const fs::path& summary) {
  const fs::path script = summary.parent_path() / "check_summary.py";
  std::ofstream(script) << R"(import json, sys
seen = set()
for number, line in enumerate(open(sys.argv[1]), 1):
    record = json.loads(line)
    key = record["set"] + "/" + record["shape"]
    if key in seen:
        sys.exit("line %d: duplicate record of %s" % (number, key))
    seen.add(key)
    print(key, record["status"], record["output"] or "-", (record["error"] or "-").replace("\n", " "))
)";
  const CommandResult r = run_command("/usr/bin/python3 " + script.string() + " " + summary.string(),
                                      summary.parent_path() / "python");
  INFO("python: " << r.err);
  REQUIRE(r.exit_code == 0);
  std::map<std::string, Record> records;
  std::istringstream lines(r.out);
  for (std::string key; lines >> key;) {
    Record record;
    lines >> record.status >> record.output;
    std::getline(lines, record.error);
    records[key] = record;
  }
  return records;
}

std::set<std::string> keys_of(const std::map<std::string, Record>& records) {
  std::set<std::string> keys;
  for (const auto& entry : records) keys.insert(entry.first);
  return keys;
}

// Every done shape's file opens with its mesh, no temporary file is left, and index.h5 has
// exactly the done shapes, each link resolving to the same mesh.
void check_results_directory(const fs::path& results, const std::map<std::string, Record>& records) {
  for (const auto& entry : fs::recursive_directory_iterator(results))
    CHECK(entry.path().string().find(".tmp") == std::string::npos);
  Hdf5Reader index((results / "index.h5").string());
  long long done = 0;
  for (const auto& [key, record] : records) {
    INFO(key);
    const bool is_done = record.status == "done" || record.status == "skipped_resume";
    CHECK(fs::exists(results / (key + ".h5")) == is_done);
    CHECK(index.has("/" + key) == is_done);
    if (!is_done) continue;
    ++done;
    CHECK(record.output == key + ".h5");
    // Closed before the link is followed: HDF5 refuses to reopen an open file through a link.
    const long long vertices = ResultFileReader((results / record.output).string()).sizes().vertices;
    CHECK(vertices > 500);
    // index.h5 is not a results file: its links are checked at the HDF5 level.
    CHECK(index.shape("/" + key + "/mesh/vertices") == std::vector<std::size_t>{static_cast<std::size_t>(vertices), 3});
  }
  CHECK(index.read_int_attribute("/", "shapes") == done);
}

std::vector<std::string> lines_of(const fs::path& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Appends `text` to the manifest line that starts with `prefix`.
void append_to_manifest_line(const fs::path& manifest, const std::string& prefix, const std::string& text) {
  std::vector<std::string> lines = lines_of(manifest);
  std::ofstream out(manifest, std::ios::trunc);
  for (const std::string& line : lines) out << line << (line.rfind(prefix, 0) == 0 ? text : "") << '\n';
}

// Starts `rsym batch` on `data` (one thread, one shape at a time, so shapes remain when the
// signal lands), waits until the summary holds a record, sends `signal` and waits for the
// process. Returns its wait status; records_at_signal is how many records there were.
int run_batch_until_first_record(const Dataset& data, const fs::path& results, int signal,
                                 std::size_t& records_at_signal) {
  const std::string command = "exec " + rsym_binary() + " " +
                              batch_arguments(data, results, "-q --threads 1 --shapes-in-flight 1") +
                              " >/dev/null 2>&1";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  bool exited = false;
  records_at_signal = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && !exited) {
    records_at_signal = lines_of(results / "summary.ndjson").size();
    if (records_at_signal >= 1) break;
    exited = waitpid(pid, &status, WNOHANG) == pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!exited) {
    kill(pid, signal);
    waitpid(pid, &status, 0);
  }
  return status;
}

}  // namespace

TEST_CASE("batch records a broken shape with its error and finishes the others", "[engine][batch]") {
  const Dataset data = make_dataset("batch-broken", 4, true);
  const fs::path results = data.dir / "results";
  const CommandResult r = run_rsym(batch_arguments(data, results), data.dir / "run");
  INFO(r.out << r.err);
  CHECK(r.exit_code == kExitSomeShapesFailed);
  CHECK(r.err.find("truncated.off") != std::string::npos);

  const std::map<std::string, Record> records = read_summary(results / "summary.ndjson");
  std::set<std::string> expected(data.good.begin(), data.good.end());
  expected.insert("broken/truncated");
  CHECK(keys_of(records) == expected);
  for (const std::string& key : data.good) CHECK(records.at(key).status == "done");
  const Record& broken = records.at("broken/truncated");
  CHECK(broken.status == "invalid_input");
  CHECK(broken.error.find("truncated.off") != std::string::npos);
  CHECK(broken.error.find("ends after 2") != std::string::npos);
  check_results_directory(results, records);

  // Every stage of the graph has its time in every record, and the counts are filled in.
  for (const std::string& line : lines_of(results / "summary.ndjson")) {
    for (int s = 0; s < kNumStages; ++s)
      CHECK(line.find("\"" + std::string(stage_name(s)) + "\": ") != std::string::npos);
    if (line.find("\"status\": \"done\"") != std::string::npos) {
      CHECK(line.find("\"vertices\": 0,") == std::string::npos);
      CHECK(line.find("\"table_entries\": 0,") == std::string::npos);
    }
  }
}

TEST_CASE("batch --resume skips up-to-date shapes and redoes a shape whose parameters changed",
          "[engine][batch]") {
  const Dataset data = make_dataset("batch-resume", 3, false);
  const fs::path results = data.dir / "results";
  REQUIRE(run_rsym(batch_arguments(data, results, "-q"), data.dir / "run").exit_code == kExitSuccess);
  std::map<std::string, fs::file_time_type> written;
  for (const std::string& key : data.good) written[key] = fs::last_write_time(results / (key + ".h5"));

  // A new per-shape parameter for the first shape, and a partial record as a kill -9 leaves it.
  append_to_manifest_line(data.manifest, "spheres s0 ", " seed=7");
  std::ofstream(results / "summary.ndjson", std::ios::app) << "{\"set\": \"spheres\", \"shape\": \"s";

  const CommandResult r = run_rsym(batch_arguments(data, results, "--resume"), data.dir / "run");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK(r.out.find("2 up to date, 1 to run") != std::string::npos);
  CHECK(r.out.find("redo spheres/s0: parameters changed") != std::string::npos);
  CHECK(fs::last_write_time(results / "spheres/s0.h5") != written["spheres/s0"]);
  CHECK(fs::last_write_time(results / "tori/s1.h5") == written["tori/s1"]);
  CHECK(fs::last_write_time(results / "spheres/s2.h5") == written["spheres/s2"]);
  CHECK(ResultFileReader((results / "spheres/s0.h5").string()).header().parameters_json.find("\"seed\": 7,") !=
        std::string::npos);

  const std::map<std::string, Record> records = read_summary(results / "summary.ndjson");
  CHECK(keys_of(records) == std::set<std::string>(data.good.begin(), data.good.end()));
  check_results_directory(results, records);

  // A missing summary is rebuilt from the files on resume.
  fs::remove(results / "summary.ndjson");
  REQUIRE(run_rsym(batch_arguments(data, results, "--resume -q"), data.dir / "run").exit_code == kExitSuccess);
  const std::map<std::string, Record> rebuilt = read_summary(results / "summary.ndjson");
  CHECK(keys_of(rebuilt) == keys_of(records));
  for (const auto& [key, record] : rebuilt) CHECK(record.status == "skipped_resume");
  CHECK(fs::last_write_time(results / "tori/s1.h5") == written["tori/s1"]);
}

TEST_CASE("batch killed with SIGKILL and resumed has every shape once and valid files", "[engine][batch]") {
  const Dataset data = make_dataset("batch-kill", 6, false);
  const fs::path results = data.dir / "results", summary = results / "summary.ndjson";
  std::size_t records_at_kill = 0;
  const int status = run_batch_until_first_record(data, results, SIGKILL, records_at_kill);
  INFO("wait status " << status);
  REQUIRE(WIFSIGNALED(status));  // killed, not finished
  REQUIRE(records_at_kill >= 1);
  REQUIRE(records_at_kill < data.good.size());
  // What a kill in the writer leaves besides: a temporary results file.
  fs::create_directories(results / "tori");
  std::ofstream(results / "tori" / "s5.h5.tmp.999999999.0123456789abcdef") << "partial";  // its process is gone

  const CommandResult r = run_rsym(batch_arguments(data, results, "--resume"), data.dir / "resume");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  const std::map<std::string, Record> records = read_summary(summary);
  CHECK(keys_of(records) == std::set<std::string>(data.good.begin(), data.good.end()));
  CHECK(lines_of(summary).size() == data.good.size());
  for (const auto& [key, record] : records) CHECK(record.status == "done");
  check_results_directory(results, records);
}

TEST_CASE("batch stopped by SIGINT keeps finished shapes, removes the ones in flight, exits 130",
          "[engine][batch]") {
  const Dataset data = make_dataset("batch-interrupt", 6, false);
  const fs::path results = data.dir / "results";
  std::size_t records_at_signal = 0;
  const int status = run_batch_until_first_record(data, results, SIGINT, records_at_signal);
  REQUIRE(records_at_signal >= 1);
  REQUIRE(records_at_signal < data.good.size());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == kExitInterrupted);
  const std::map<std::string, Record> records = read_summary(results / "summary.ndjson");
  CHECK(records.size() < data.good.size());
  int done = 0;
  for (const auto& [key, record] : records) {
    INFO(key);
    CHECK((record.status == "done" || record.status == "cancelled"));
    done += record.status == "done";
  }
  CHECK(done >= 1);
  check_results_directory(results, records);
}

TEST_CASE("batch --shard 0/2 and 1/2 then merge give the unsharded set of shapes", "[engine][batch]") {
  const Dataset data = make_dataset("batch-shard", 3, true);
  const fs::path results = data.dir / "results";
  std::set<std::string> shard_keys[2];
  for (int k = 0; k < 2; ++k) {
    const CommandResult r = run_rsym(batch_arguments(data, results, "-q --shard " + std::to_string(k) + "/2"),
                                     data.dir / "run");
    INFO(r.out << r.err);
    CHECK((r.exit_code == kExitSuccess || r.exit_code == kExitSomeShapesFailed));
    shard_keys[k] = keys_of(read_summary(results / ("summary.shard-" + std::to_string(k) + "-of-2.ndjson")));
  }
  CHECK_FALSE(fs::exists(results / "index.h5"));
  CHECK_FALSE(fs::exists(results / "summary.ndjson"));
  // Shape i of the manifest goes to shard i % 2.
  CHECK(shard_keys[0] == std::set<std::string>{"spheres/s0", "spheres/s2"});
  CHECK(shard_keys[1] == std::set<std::string>{"tori/s1", "broken/truncated"});

  const CommandResult merged = run_rsym("merge " + results.string(), data.dir / "merge");
  INFO(merged.out << merged.err);
  CHECK(merged.exit_code == kExitSomeShapesFailed);  // the broken shape
  const std::map<std::string, Record> records = read_summary(results / "summary.ndjson");
  std::set<std::string> all = shard_keys[0];
  all.insert(shard_keys[1].begin(), shard_keys[1].end());
  CHECK(keys_of(records) == all);
  CHECK(records.at("broken/truncated").status == "invalid_input");
  check_results_directory(results, records);

  // A shape file whose record was lost is recovered from the file itself.
  fs::remove(results / "summary.shard-0-of-2.ndjson");
  fs::remove(results / "summary.ndjson");
  REQUIRE(run_rsym("merge -q " + results.string(), data.dir / "merge").exit_code == kExitSomeShapesFailed);
  const std::map<std::string, Record> recovered = read_summary(results / "summary.ndjson");
  CHECK(keys_of(recovered) == all);
  CHECK(recovered.at("spheres/s0").status == "skipped_resume");
  check_results_directory(results, recovered);
}

TEST_CASE("batch --only runs the shapes whose set/shape matches the glob", "[engine][batch]") {
  const Dataset data = make_dataset("batch-only", 3, true);
  const fs::path results = data.dir / "results";
  const CommandResult r = run_rsym(batch_arguments(data, results, "--only 'tori/*'"), data.dir / "run");
  INFO(r.out << r.err);
  CHECK(r.exit_code == kExitSuccess);
  const std::map<std::string, Record> records = read_summary(results / "summary.ndjson");
  CHECK(keys_of(records) == std::set<std::string>{"tori/s1"});
  check_results_directory(results, records);
  CHECK_FALSE(fs::exists(results / "spheres"));
  // A glob that selects nothing is a usage error naming the manifest, not a silent success.
  const CommandResult none = run_rsym(batch_arguments(data, data.dir / "none", "--only 'nomatch/*'"), data.dir / "run");
  CHECK(none.exit_code == kExitUsage);
  CHECK(none.err.find("selects none") != std::string::npos);
  CHECK(none.err.find("datasets.txt") != std::string::npos);
  CHECK(std::count(none.err.begin(), none.err.end(), '\n') == 1);
}

TEST_CASE("batch rejects a bad manifest with one line naming the file and line, exit 3", "[engine][batch]") {
  const Dataset data = make_dataset("batch-manifest", 1, false);
  const fs::path results = data.dir / "results";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"spheres s9 meshes/s0.off -\n", "expected 'set shape mesh truth_format truth_files"},
      {"spheres s0 meshes/s0.off - -\n", "duplicate shape spheres/s0"},
      {"spheres s9 meshes/s0.off - - radius_fraction=7\n", "radius_fraction=7: out of range"},
      {"spheres s9 meshes/s0.off - - radius=0.1\n", "unknown parameter 'radius'"},
      {"spheres s9 meshes/s0.off - - seed\n", "expected key=value, got 'seed'"},
      {"../up s9 meshes/s0.off - -\n", "set name '../up'"},
  };
  for (const auto& [line, words] : cases) {
    INFO(line);
    const std::string original = read_text(data.manifest);
    std::ofstream(data.manifest, std::ios::app) << line;
    const CommandResult r = run_rsym(batch_arguments(data, results), data.dir / "run");
    std::ofstream(data.manifest, std::ios::trunc) << original;
    INFO(r.err);
    CHECK(r.exit_code == kExitInvalidInput);
    std::string message = r.err;
    while (!message.empty() && message.back() == '\n') message.pop_back();
    CHECK(message.find('\n') == std::string::npos);
    CHECK(message.find(data.manifest.string() + ":4: ") != std::string::npos);
    CHECK(message.find(words) != std::string::npos);
    CHECK_FALSE(fs::exists(results));
  }
  const CommandResult missing = run_rsym("batch " + (data.dir / "nope.txt").string() + " -o " + results.string(),
                                         data.dir / "run");
  CHECK(missing.exit_code == kExitInvalidInput);
  CHECK(missing.err.find("nope.txt: cannot read") != std::string::npos);
}
