// Tests of io/hdf5_file.h: round trips of every type and shape, attributes, appendable
// datasets, zero-row datasets, the atomic .tmp + rename, the edit mode, one-line error
// messages, and an independent check of the files with h5py (/usr/bin/python3).
#include <catch2/catch.hpp>

#include <hdf5.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/hdf5_file.h"
#include "kernels/angles.h"
#include "kernels/errors.h"

namespace fs = std::filesystem;
using rsym::Hdf5Reader;
using rsym::Hdf5Writer;
using rsym::InvalidInputException;
using rsym::OutputException;

namespace {

// A fresh directory under the system temp dir, removed with its contents at scope exit.
struct TempDir {
  fs::path dir;
  TempDir() {
    static std::atomic<int> counter{0};
    dir = fs::temp_directory_path() /
          ("rsym_h5_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

template <class T>
std::vector<T> make_values(std::size_t n) {
  std::vector<T> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::is_floating_point<T>::value)
      v[i] = static_cast<T>(0.25 * static_cast<double>(i) - 3.0);
    else if (std::is_signed<T>::value)
      v[i] = static_cast<T>(static_cast<std::int64_t>(i % 1000) - 500);
    else
      v[i] = static_cast<T>(i % 251);
  }
  return v;
}

// Runs f, which must throw E; returns the message.
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("unexpected exception type: " << e.what());
  }
  FAIL("no exception thrown");
  return "";
}

using rsym::kPi;


bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

// Captures what is written to file descriptor 2 while alive (HDF5 prints its errors there).
struct StderrCapture {
  std::string path;
  int saved = -1;
  explicit StderrCapture(const std::string& p) : path(p) {
    std::fflush(stderr);
    saved = ::dup(2);
    std::FILE* f = std::fopen(path.c_str(), "w");
    ::dup2(::fileno(f), 2);
    std::fclose(f);
  }
  std::string finish() {
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

}  // namespace

TEMPLATE_TEST_CASE("Hdf5 datasets round-trip every type and shape", "[io][hdf5]", double, float, std::int32_t,
                   std::int64_t, std::uint8_t) {
  TempDir tmp;
  const std::string path = tmp.file("types.h5");
  const auto one_d = make_values<TestType>(7);
  const auto two_d = make_values<TestType>(5 * 3);
  const auto six = make_values<TestType>(4 * 6);
  const auto big = make_values<TestType>(70001 * 2);  // more than one chunk of 65536 rows
  {
    Hdf5Writer w(path);
    w.write_dataset("/a/one_d", one_d.data(), 7);
    w.write_dataset("/a/two_d", two_d.data(), 5, 3);
    w.write_dataset("b/c/six", six, 6);  // vector overload, relative path
    w.write_dataset("/big", big.data(), 70001, 2);
    w.write_dataset("/single", one_d.data(), 1, 1);
    w.close();
  }
  Hdf5Reader r(path);
  CHECK(r.has("/a"));
  CHECK(r.has("/a/one_d"));
  CHECK(r.has("/b/c/six"));
  CHECK_FALSE(r.has("/a/nothing"));
  CHECK_FALSE(r.has("/nothing/deeper"));
  CHECK(r.shape("/a/one_d") == std::vector<std::size_t>{7});
  CHECK(r.shape("/a/two_d") == std::vector<std::size_t>{5, 3});
  CHECK(r.shape("/b/c/six") == std::vector<std::size_t>{4, 6});
  CHECK(r.shape("/big") == std::vector<std::size_t>{70001, 2});
  CHECK(r.shape("/single") == std::vector<std::size_t>{1});
  CHECK(r.read<TestType>("/a/one_d") == one_d);
  CHECK(r.read<TestType>("/a/two_d") == two_d);
  CHECK(r.read<TestType>("/b/c/six") == six);
  CHECK(r.read<TestType>("/big") == big);
  CHECK(r.read<TestType>("/single") == std::vector<TestType>{one_d[0]});
}

TEST_CASE("Hdf5Reader converts from the stored type", "[io][hdf5]") {
  TempDir tmp;
  const std::string path = tmp.file("convert.h5");
  const std::vector<std::int32_t> ints = {-2, 0, 7, 100000};
  const std::vector<double> reals = {0.5, -1.25, 3.0e10};
  {
    Hdf5Writer w(path);
    w.write_dataset("/ints", ints);
    w.write_dataset("/reals", reals);
    w.close();
  }
  Hdf5Reader r(path);
  CHECK(r.read<double>("/ints") == std::vector<double>{-2, 0, 7, 100000});
  CHECK(r.read<std::int64_t>("/ints") == std::vector<std::int64_t>{-2, 0, 7, 100000});
  const auto f = r.read<float>("/reals");
  REQUIRE(f.size() == 3);
  CHECK(f[0] == 0.5f);
  CHECK(f[1] == -1.25f);
  CHECK(f[2] == Approx(3.0e10f));
}

TEST_CASE("Hdf5 attributes round-trip and are replaced", "[io][hdf5]") {
  TempDir tmp;
  const std::string path = tmp.file("attrs.h5");
  const std::string utf8 = "caf\xC3\xA9 \xCF\x80 \xE2\x86\x92 r";  // "café π → r"
  const std::string json = std::string("{\"k\": ") + std::string(100000, '7') + "}";  // > 64 KiB
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0};
  {
    Hdf5Writer w(path);
    w.write_attribute("/", "format_version", 1);  // int -> int64 overload
    w.write_attribute("/", "rsym_version", "0.1.0");
    w.write_attribute("/", "empty", std::string());
    w.write_attribute("/", "utf8", utf8);
    w.write_attribute("/", "parameters", json);
    w.write_attribute("/", "R", std::sqrt(100.0 / kPi));
    w.write_attribute("/", "count", std::size_t(12345678901));
    w.write_attribute("/", "negative", std::int64_t(-5));
    w.write_attribute("/geodesics", "max_distance", 2.5);  // group created on demand
    w.write_dataset("/mesh/vertices", xyz, 3);
    w.write_attribute("/mesh/vertices", "units", "mesh");  // attribute on a dataset
    w.write_attribute("/", "replaced", "first");
    w.write_attribute("/", "replaced", std::int64_t(2));  // replaced, with another type
    w.write_attribute("/", "replaced", 3.5);
    w.close();
  }
  Hdf5Reader r(path);
  CHECK(r.read_int_attribute("/", "format_version") == 1);
  CHECK(r.read_double_attribute("/", "format_version") == 1.0);  // integers convert to double
  CHECK(r.read_string_attribute("/", "rsym_version") == "0.1.0");
  CHECK(r.read_string_attribute("/", "empty").empty());
  CHECK(r.read_string_attribute("/", "utf8") == utf8);
  CHECK(r.read_string_attribute("/", "parameters") == json);
  CHECK(r.read_double_attribute("/", "R") == std::sqrt(100.0 / kPi));
  CHECK(r.read_int_attribute("/", "count") == 12345678901);
  CHECK(r.read_int_attribute("/", "negative") == -5);
  CHECK(r.read_double_attribute("/geodesics", "max_distance") == 2.5);
  CHECK(r.read_string_attribute("/mesh/vertices", "units") == "mesh");
  CHECK(r.read_double_attribute("/", "replaced") == 3.5);
  CHECK(r.has_attribute("/", "rsym_version"));
  CHECK(r.has_attribute("geodesics", "max_distance"));
  CHECK_FALSE(r.has_attribute("/", "nope"));
  CHECK_FALSE(r.has_attribute("/nope", "nope"));

  // Wrong kinds are input errors naming file and attribute.
  auto m = message_of<InvalidInputException>([&] { r.read_int_attribute("/", "rsym_version"); });
  CHECK(m == path + ": attribute rsym_version of / is not an integer");
  m = message_of<InvalidInputException>([&] { r.read_int_attribute("/", "R"); });
  CHECK(m == path + ": attribute R of / is not an integer");
  m = message_of<InvalidInputException>([&] { r.read_string_attribute("/", "R"); });
  CHECK(m == path + ": attribute R of / is not a string");
  m = message_of<InvalidInputException>([&] { r.read_double_attribute("/geodesics", "min_distance"); });
  CHECK(m == path + ": attribute min_distance of /geodesics not found");
  m = message_of<InvalidInputException>([&] { r.read_double_attribute("/slippage", "x"); });
  CHECK(m == path + ": object /slippage not found");
}

TEST_CASE("Hdf5 appendable datasets appended in uneven chunks", "[io][hdf5]") {
  TempDir tmp;
  const std::string path = tmp.file("append.h5");
  const std::size_t cols = 3;
  const auto all = make_values<float>(40 * cols);
  const auto ids = make_values<std::int32_t>(29);
  std::vector<std::int64_t> scoped_values;
  {
    Hdf5Writer w(path);
    auto a = w.create_appendable<float>("/geodesics/direction3", cols, 4);
    CHECK(a.is_open());
    CHECK(a.rows() == 0);
    CHECK(a.cols() == cols);
    CHECK(a.path() == "/geodesics/direction3");
    std::size_t at = 0;
    for (std::size_t n : {1, 2, 5, 0, 9, 3, 4, 1}) {
      a.append(all.data() + at * cols, n);
      at += n;
      CHECK(a.rows() == at);
    }
    a.flush();  // a mid-way flush leaves the dataset unaligned to its chunks; later appends realign
    a.append(std::vector<float>(all.begin() + static_cast<long>(at * cols), all.end()));  // the rest
    CHECK(a.rows() == 40);
    const auto m = message_of<OutputException>([&] { a.append(std::vector<float>(4, 0.f)); });
    CHECK(m == path + ": dataset /geodesics/direction3: 4 values is not a multiple of 3 columns");

    // 1-D, default chunk size, flushed by the writer's close().
    auto b = w.create_appendable<std::int32_t>("/geodesics/neighbor");
    b.append(ids.data(), 10);
    b.append(ids.data() + 10, 19);

    // Destroyed before the writer closes: its destructor flushes.
    {
      auto c = w.create_appendable<std::int64_t>("/scoped", 2, 3);
      for (std::int64_t i = 0; i < 11; ++i) {
        const std::int64_t row[2] = {i, -i};
        c.append(row, 1);
        scoped_values.push_back(i);
        scoped_values.push_back(-i);
      }
    }
    // Explicitly closed, then moved-from and reassigned.
    rsym::AppendableDataset<double> d;
    CHECK_FALSE(d.is_open());
    d = w.create_appendable<double>("/closed", 1, 2);
    const double three[3] = {1, 2, 3};
    d.append(three, 3);
    d.close();
    CHECK_FALSE(d.is_open());
    CHECK_THROWS_AS(d.append(three, 1), OutputException);

    w.close();
    // Appending after the writer closed is an output error naming file and dataset.
    const auto m2 = message_of<OutputException>([&] { b.append(ids.data(), 1); });
    CHECK(m2 == path + ": dataset /geodesics/neighbor: written after the file was closed");
  }
  Hdf5Reader r(path);
  CHECK(r.shape("/geodesics/direction3") == std::vector<std::size_t>{40, 3});
  CHECK(r.read<float>("/geodesics/direction3") == all);
  CHECK(r.shape("/geodesics/neighbor") == std::vector<std::size_t>{29});
  CHECK(r.read<std::int32_t>("/geodesics/neighbor") == ids);
  CHECK(r.shape("/scoped") == std::vector<std::size_t>{11, 2});
  CHECK(r.read<std::int64_t>("/scoped") == scoped_values);
  CHECK(r.read<double>("/closed") == std::vector<double>{1, 2, 3});
}

// The allocated bytes of a dataset's chunks, and its filter count, through the C API.
std::pair<hsize_t, int> storage_and_filters(const std::string& path, const std::string& dataset) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t dset = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(dset);
  const std::pair<hsize_t, int> out(H5Dget_storage_size(dset), H5Pget_nfilters(dcpl));
  H5Pclose(dcpl);
  H5Dclose(dset);
  H5Fclose(file);
  return out;
}

TEST_CASE("Hdf5 appendable datasets: whole chunks filtered in parallel, or stored unfiltered", "[io][hdf5]") {
  TempDir tmp;
  const std::string path = tmp.file("chunks.h5");
  const std::size_t chunk = 1000, cols = 2, rows = 12 * chunk + 37;
  // Chunks that deflate shrinks (a ramp) and chunks it cannot (pseudo-random bits, stored with
  // deflate marked skipped), so both kinds are read back.
  std::vector<float> values(rows * cols);
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < values.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    const bool noisy = (i / (chunk * cols)) % 3 == 2;
    if (noisy)
      std::memcpy(&values[i], &state, sizeof state);  // any bit pattern: compared as bytes
    else
      values[i] = static_cast<float>(i % 97);
  }
  {
    Hdf5Writer w(path);
    auto filtered = w.create_appendable<float>("/filtered", cols, chunk);
    auto plain = w.create_appendable<float>("/plain", cols, chunk, Hdf5Writer::Compression::None);
    // Several whole chunks in one append (filtered together), then a ragged rest.
    filtered.append(values.data(), 5 * chunk);
    filtered.append(values.data() + 5 * chunk * cols, 3);
    filtered.append(values.data() + (5 * chunk + 3) * cols, rows - 5 * chunk - 3);
    plain.append(values.data(), rows);
    w.close();
  }
  {
    Hdf5Reader r(path);
    CHECK(r.shape("/filtered") == std::vector<std::size_t>{rows, cols});
    const std::vector<float> filtered = r.read<float>("/filtered"), plain = r.read<float>("/plain");
    REQUIRE(filtered.size() == values.size());
    REQUIRE(plain.size() == values.size());
    CHECK(std::memcmp(filtered.data(), values.data(), values.size() * sizeof(float)) == 0);
    CHECK(std::memcmp(plain.data(), values.data(), values.size() * sizeof(float)) == 0);
  }
  const auto [filtered_bytes, filtered_filters] = storage_and_filters(path, "/filtered");
  const auto [plain_bytes, plain_filters] = storage_and_filters(path, "/plain");
  CHECK(filtered_filters == 2);  // shuffle, deflate
  CHECK(plain_filters == 0);
  CHECK(plain_bytes >= rows * cols * sizeof(float));
  CHECK(filtered_bytes < plain_bytes / 2);
}

TEST_CASE("Hdf5 zero-row datasets", "[io][hdf5]") {
  TempDir tmp;
  const std::string path = tmp.file("empty.h5");
  {
    Hdf5Writer w(path);
    w.write_dataset<std::int32_t>("/geodesics/neighbor", nullptr, 0);
    w.write_dataset<float>("/geodesics/direction", nullptr, 0, 2);
    w.write_dataset("/geodesics/distance", std::vector<float>());
    const std::vector<std::int64_t> offsets = {0, 0, 0};
    w.write_dataset("/geodesics/offsets", offsets);
    auto a = w.create_appendable<double>("/never_appended", 6);
    auto b = w.create_appendable<std::uint8_t>("/never_appended_1d");
    w.close();
  }
  Hdf5Reader r(path);
  CHECK(r.shape("/geodesics/neighbor") == std::vector<std::size_t>{0});
  CHECK(r.shape("/geodesics/direction") == std::vector<std::size_t>{0, 2});
  CHECK(r.shape("/geodesics/distance") == std::vector<std::size_t>{0});
  CHECK(r.shape("/never_appended") == std::vector<std::size_t>{0, 6});
  CHECK(r.shape("/never_appended_1d") == std::vector<std::size_t>{0});
  CHECK(r.read<std::int32_t>("/geodesics/neighbor").empty());
  CHECK(r.read<float>("/geodesics/direction").empty());
  CHECK(r.read<double>("/never_appended").empty());
  CHECK(r.read<std::int64_t>("/geodesics/offsets") == std::vector<std::int64_t>{0, 0, 0});
}

TEST_CASE("Hdf5Writer writes PATH.tmp.<pid>.<random> and renames it on close", "[io][hdf5]") {
  TempDir tmp;
  const std::string path = tmp.file("out.h5");
  const std::vector<double> v = {1, 2, 3};
  // The temporaries of PATH in its directory.
  const auto temporaries = [&] {
    int n = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(fs::path(path).parent_path()))
      n += e.path().filename().string().rfind("out.h5.tmp.", 0) == 0;
    return n;
  };
  {
    Hdf5Writer w(path);
    w.write_dataset("/x", v);
    CHECK(temporaries() == 1);
    CHECK_FALSE(fs::exists(path));
    CHECK(w.is_open());
    w.close();
    CHECK_FALSE(w.is_open());
    w.close();  // idempotent
    CHECK(fs::exists(path));
    CHECK(temporaries() == 0);
  }
  // A writer destroyed without close() (an exception unwinding) leaves the old file untouched.
  try {
    Hdf5Writer w(path);
    w.write_dataset("/x", std::vector<double>{9, 9});
    throw std::runtime_error("stage failed");
  } catch (const std::runtime_error&) {
  }
  CHECK(temporaries() == 0);
  Hdf5Reader r(path);
  CHECK(r.read<double>("/x") == v);

  // Moving a writer keeps one owner.
  Hdf5Writer a(tmp.file("moved.h5"));
  Hdf5Writer b(std::move(a));
  b.write_dataset("/y", v);
  b.close();
  CHECK(Hdf5Reader(tmp.file("moved.h5")).read<double>("/y") == v);
}

TEST_CASE("Hdf5Writer edit mode replaces datasets and attributes in place", "[io][hdf5]") {
  TempDir tmp;
  const std::string path = tmp.file("run.h5");
  {
    Hdf5Writer w(path);
    w.write_attribute("/", "format_version", 1);
    w.write_attribute("/", "command_line", "rsym run in.off");
    w.write_dataset("/discrete/label", std::vector<std::int32_t>{1, 2, 3, 4});
    w.write_dataset("/mesh/vertices", std::vector<double>{0, 1, 2}, 3);
    w.write_dataset("/stale", std::vector<double>{5});
    w.close();
  }
  {
    Hdf5Writer e(path, Hdf5Writer::Mode::Edit);
    CHECK(e.has("/discrete/label"));
    CHECK_FALSE(fs::exists(path + ".tmp"));
    e.write_dataset("/discrete/label", std::vector<std::uint8_t>{7, 8});  // new size and type
    e.write_attribute("/", "command_line", "rsym reclassify run.h5");
    e.write_attribute("/discrete", "threshold", 0.75);
    auto a = e.create_appendable<float>("/discrete/score");
    a.append(std::vector<float>{0.5f, 0.25f});
    e.remove("/stale");
    e.remove("/not_there");  // no-op
    // A group is never replaced by a dataset.
    const auto m = message_of<OutputException>([&] { e.write_dataset("/mesh", std::vector<double>{1}); });
    CHECK(m == path + ": /mesh exists and is not a dataset");
    e.close();
  }
  Hdf5Reader r(path);
  CHECK(r.read<std::uint8_t>("/discrete/label") == std::vector<std::uint8_t>{7, 8});
  CHECK(r.read<float>("/discrete/score") == std::vector<float>{0.5f, 0.25f});
  CHECK(r.read_string_attribute("/", "command_line") == "rsym reclassify run.h5");
  CHECK(r.read_int_attribute("/", "format_version") == 1);
  CHECK(r.read_double_attribute("/discrete", "threshold") == 0.75);
  CHECK(r.read<double>("/mesh/vertices") == std::vector<double>{0, 1, 2});
  CHECK_FALSE(r.has("/stale"));

  const std::string missing = tmp.file("missing.h5");
  auto m = message_of<InvalidInputException>([&] { Hdf5Writer e(missing, Hdf5Writer::Mode::Edit); });
  CHECK(m == missing + ": file not found");
  const std::string text = tmp.file("text.h5");
  std::ofstream(text) << "not hdf5\n";
  m = message_of<InvalidInputException>([&] { Hdf5Writer e(text, Hdf5Writer::Mode::Edit); });
  CHECK(m == text + ": not an HDF5 file");
}

TEST_CASE("Hdf5 errors are one line naming the file and the object", "[io][hdf5]") {
  TempDir tmp;
  const std::string good = tmp.file("out.h5");
  {
    Hdf5Writer w(good);
    w.write_dataset("/geodesics/offsets", std::vector<std::int64_t>{0});
    w.close();
  }
  const std::string text = tmp.file("mesh.off");
  std::ofstream(text) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string missing = tmp.file("nowhere.h5");
  const std::string bad_dir = tmp.file("no_such_dir/out.h5");

  StderrCapture capture(tmp.file("stderr.txt"));
  const auto m_missing = message_of<InvalidInputException>([&] { Hdf5Reader r(missing); });
  const auto m_text = message_of<InvalidInputException>([&] { Hdf5Reader r(text); });
  const auto m_dir = message_of<InvalidInputException>([&] { Hdf5Reader r(tmp.dir.string()); });
  Hdf5Reader r(good);
  const auto m_dataset = message_of<InvalidInputException>([&] { r.read<float>("/geodesics/distance"); });
  const auto m_shape = message_of<InvalidInputException>([&] { r.shape("/slippage/x"); });
  const auto m_group = message_of<InvalidInputException>([&] { r.read<double>("/geodesics"); });
  const auto m_create = message_of<OutputException>([&] { Hdf5Writer w(bad_dir); });
  const auto m_cols = message_of<OutputException>([&] {
    Hdf5Writer w(tmp.file("cols.h5"));
    w.write_dataset<double>("/x", nullptr, 0, 0);
  });
  const std::string stderr_text = capture.finish();

  CHECK(m_missing == missing + ": file not found");
  CHECK(m_text == text + ": not an HDF5 file");
  CHECK(m_dir.rfind(tmp.dir.string() + ": ", 0) == 0);
  CHECK(m_dataset == good + ": dataset /geodesics/distance not found");
  CHECK(m_shape == good + ": dataset /slippage/x not found");
  CHECK(m_group == good + ": /geodesics is not a dataset");
  CHECK(m_create.rfind(bad_dir + ": cannot create file " + bad_dir + ".tmp", 0) == 0);
  CHECK(m_cols == tmp.file("cols.h5") + ": dataset /x: cols must be at least 1");
  for (const auto& m : {m_missing, m_text, m_dir, m_dataset, m_shape, m_group, m_create, m_cols}) {
    INFO(m);
    CHECK(one_line(m));
  }
  INFO(stderr_text);
  CHECK(stderr_text.empty());  // HDF5's own error stack is not printed
  CHECK_FALSE(fs::exists(tmp.file("cols.h5")));
  CHECK_FALSE(fs::exists(tmp.file("cols.h5.tmp")));
}

TEST_CASE("Hdf5Reader refuses a dataset with chunks missing", "[io][hdf5]") {
  // Written with the HDF5 C API as a damaged file would look: /partial declares 8 floats in
  // chunks of 4, and only the first chunk was ever written (the rest would read as fill values).
  TempDir tmp;
  const std::string path = tmp.file("partial.h5");
  {
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hsize_t dims[1] = {8}, chunk[1] = {4}, count[1] = {4}, start[1] = {0};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, chunk);
    H5Pset_deflate(dcpl, 4);
    const float values[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    const hid_t whole = H5Dcreate2(file, "/whole", H5T_NATIVE_FLOAT, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    const hid_t partial = H5Dcreate2(file, "/partial", H5T_NATIVE_FLOAT, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    REQUIRE(whole >= 0);
    REQUIRE(partial >= 0);
    H5Dwrite(whole, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
    const hid_t first_chunk = H5Scopy(space);
    H5Sselect_hyperslab(first_chunk, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hid_t memory = H5Screate_simple(1, count, nullptr);
    H5Dwrite(partial, H5T_NATIVE_FLOAT, memory, first_chunk, H5P_DEFAULT, values);
    for (hid_t s : {memory, first_chunk}) H5Sclose(s);
    for (hid_t d : {whole, partial}) H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(file);
  }
  Hdf5Reader r(path);
  CHECK(r.read<float>("/whole") == std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8});
  const auto message = message_of<InvalidInputException>([&] { r.read<float>("/partial"); });
  CHECK(message == path + ": dataset /partial stores 1 of its 2 chunks (the file is damaged)");
}

TEST_CASE("Hdf5 files read back by h5py (independent reader)", "[io][hdf5][h5py]") {
  if (std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0) {
    WARN("skipped: /usr/bin/python3 cannot import h5py");
    return;
  }
  TempDir tmp;
  const std::string path = tmp.file("run.h5");
  // A small file in the layout of docs/FORMAT.md: 4 vertices, 2 faces, 3 samples.
  const std::vector<double> vertices = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<std::int32_t> faces = {0, 1, 2, 0, 2, 3};
  const std::vector<std::int64_t> offsets = {0, 2, 3, 5};
  const std::vector<std::int32_t> neighbor = {1, 2, 0, 0, 1};
  const std::vector<float> distance = {1.0f, 1.5f, 1.0f, 1.5f, 0.75f};
  const std::vector<float> direction = {1, 0, 0, 1, -1, 0, 0, -1, 0.6f, 0.8f};
  const std::vector<std::uint8_t> flags = {1, 0, 1};
  {
    Hdf5Writer w(path);
    w.write_attribute("/", "format_version", 1);
    w.write_attribute("/", "rsym_version", "0.1.0");
    w.write_attribute("/", "command_line", "rsym run caf\xC3\xA9.off");
    w.write_attribute("/", "R", std::sqrt(100.0 / kPi));
    w.write_dataset("/mesh/vertices", vertices, 3);
    w.write_dataset("/mesh/faces", faces, 3);
    w.write_dataset("/geodesics/offsets", offsets);
    w.write_attribute("/geodesics", "max_distance", 2.0);
    auto nb = w.create_appendable<std::int32_t>("/geodesics/neighbor", 1, 2);
    auto di = w.create_appendable<float>("/geodesics/distance", 1, 2);
    auto dr = w.create_appendable<float>("/geodesics/direction", 2, 2);
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {  // one sample row at a time
      const auto b = static_cast<std::size_t>(offsets[i]);
      const auto n = static_cast<std::size_t>(offsets[i + 1]) - b;
      nb.append(neighbor.data() + b, n);
      di.append(distance.data() + b, n);
      dr.append(direction.data() + 2 * b, n);
    }
    w.write_dataset("/flags", flags);
    w.write_dataset<float>("/empty2d", nullptr, 0, 2);
    w.close();
  }
  const std::string script = tmp.file("check.py");
  std::ofstream(script) << R"PY(import sys
import h5py, numpy as np
def s(x): return x.decode('utf-8') if isinstance(x, bytes) else str(x)
f = h5py.File(sys.argv[1], 'r')
expect = {'/mesh/vertices': ((4, 3), 'float64'), '/mesh/faces': ((2, 3), 'int32'),
          '/geodesics/offsets': ((4,), 'int64'), '/geodesics/neighbor': ((5,), 'int32'),
          '/geodesics/distance': ((5,), 'float32'), '/geodesics/direction': ((5, 2), 'float32'),
          '/flags': ((3,), 'uint8'), '/empty2d': ((0, 2), 'float32')}
for name, (shape, dtype) in expect.items():
    d = f[name]
    assert d.shape == shape, (name, d.shape)
    assert d.dtype == np.dtype(dtype), (name, d.dtype)
    assert d.dtype.byteorder in ('<', '=', '|'), (name, d.dtype.byteorder)
    assert d.chunks is not None, name
    assert d.compression == 'gzip' and d.compression_opts == 1, (name, d.compression, d.compression_opts)
    assert d.shuffle, name
assert f['/empty2d'].maxshape == (None, 2), f['/empty2d'].maxshape
assert f['/geodesics/direction'].maxshape == (None, 2)
assert f['/mesh/vertices'].maxshape == (4, 3)
assert f['/mesh/vertices'][2].tolist() == [1.0, 1.0, 0.0]
assert f['/mesh/faces'][1].tolist() == [0, 2, 3]
assert f['/flags'][:].tolist() == [1, 0, 1]
a = f.attrs
assert int(a['format_version']) == 1 and np.asarray(a['format_version']).dtype == np.int64
assert s(a['rsym_version']) == '0.1.0', a['rsym_version']
assert s(a['command_line']) == 'rsym run caf\u00e9.off', a['command_line']
assert abs(float(a['R']) - (100 / np.pi) ** 0.5) < 1e-12
assert float(f['/geodesics'].attrs['max_distance']) == 2.0
# Rebuild row i of the geodesic table, as in docs/FORMAT.md.
g = f['/geodesics']
off = g['offsets'][:]
i = 2
b, e = off[i], off[i + 1]
k = g['neighbor'][b:e]; d = g['distance'][b:e]; c = g['direction'][b:e]
assert k.tolist() == [0, 1] and d.tolist() == [1.5, 0.75], (k, d)
assert np.allclose(np.arctan2(c[:, 1], c[:, 0]), [-np.pi / 2, np.arctan2(0.8, 0.6)])
print('h5py ok')
)PY";
  const std::string cmd = "/usr/bin/python3 " + script + " " + path;
  INFO(cmd);
  CHECK(std::system(cmd.c_str()) == 0);
}
