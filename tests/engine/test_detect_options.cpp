// The detect options on the command line (engine/detect_options.h): values outside a
// parameter's range, NaN and infinities, and signed input to unsigned options are refused.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/cli_checks.h"
#include "engine/detect_options.h"

using namespace rsym;

namespace {

// Parses `arguments` as options of a detect-like command; true when CLI11 accepts them.
bool parses(std::vector<std::string> arguments, DetectParameters& parameters) {
  CLI::App app("test");
  add_detect_parameter_options(app, parameters);
  std::vector<const char*> argv{"rsym"};
  for (const std::string& a : arguments) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
    return true;
  } catch (const CLI::ParseError&) {
    return false;
  }
}

}  // namespace

TEST_CASE("detect options refuse NaN, infinities and out-of-range values", "[engine][options]") {
  DetectParameters p;
  CHECK(parses({"--spacing-fraction", "0.2", "--epsilon-factor", "1.5"}, p));
  CHECK(p.spacing_fraction == 0.2);
  CHECK(p.epsilon_factor == 1.5);
  for (const char* option : {"--spacing-fraction", "--epsilon-factor", "--sfe-sigma", "--slippage-threshold",
                             "--radius-fraction"}) {
    for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "1e999", "0.1x", ""}) {
      DetectParameters q;
      INFO(option << " " << bad);
      CHECK_FALSE(parses({option, bad}, q));
    }
  }
  DetectParameters q;
  CHECK_FALSE(parses({"--spacing-fraction", "-0.5"}, q));
}

TEST_CASE("--radius-fraction takes one r or a list of distinct scales", "[engine][options][scales]") {
  DetectParameters p;
  REQUIRE(parses({"--radius-fraction", "0.1,0.3,0.2"}, p));
  CHECK(p.radius_fraction == 0.1);
  CHECK(p.radius_fractions == std::vector<double>{0.1, 0.3, 0.2});  // in the order given
  CHECK(p.scales() == p.radius_fractions);
  DetectParameters one;
  REQUIRE(parses({"--radius-fraction", "0.2"}, one));
  CHECK(one.radius_fractions.empty());
  CHECK(one.scales() == std::vector<double>{0.2});
  // Each scale's parameters JSON holds its own radius_fraction and no list.
  CHECK(p.to_json().find("\"radius_fraction\": 0.1,") != std::string::npos);
  CHECK(p.to_json().find("0.3") == std::string::npos);
  for (const char* bad : {"0.1,", ",0.1", "0.1,,0.2", "0.1,0.1", "0.1,nan", "0.1,2", "0.1;0.2", "0.1 0.2"}) {
    DetectParameters q;
    INFO(bad);
    CHECK_FALSE(parses({"--radius-fraction", bad}, q));
  }
  // A manifest override sets the list, or one scale in place of it.
  DetectParameters m = p;
  apply_parameter_override(m, "radius_fraction", "0.3");
  CHECK(m.scales() == std::vector<double>{0.3});
  apply_parameter_override(m, "radius_fraction", "0.2,0.4");
  CHECK(m.scales() == std::vector<double>{0.2, 0.4});
  CHECK_THROWS_WITH(apply_parameter_override(m, "radius_fraction", "0.2,0.2"),
                    Catch::Contains("radius_fraction=0.2,0.2: '0.2' listed twice"));
  CHECK_THROWS_WITH(apply_parameter_override(m, "radius_fraction", "7"),
                    Catch::Contains("radius_fraction=7: out of range"));
}

TEST_CASE("unsigned detect options refuse a sign instead of wrapping", "[engine][options]") {
  DetectParameters p;
  CHECK(parses({"--seed", "18446744073709551615"}, p));
  CHECK(p.seed == 18446744073709551615ull);
  for (const char* bad : {"-1", "+1", "1.5", "0x10", "nan"}) {
    DetectParameters q;
    INFO(bad);
    CHECK_FALSE(parses({"--seed", bad}, q));
    CHECK(q.seed == DetectParameters().seed);
  }
}

TEST_CASE("finite_range names the value and the range", "[engine][options]") {
  CLI::Validator check = finite_range(0.0, 1.0);
  std::string nan = "nan", high = "2", fine = "0.5";
  CHECK(check(nan).find("not a finite number") != std::string::npos);
  CHECK(check(high).find("not in [0, 1]") != std::string::npos);
  CHECK(check(fine).empty());
}
