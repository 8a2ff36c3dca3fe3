// The shared command line (clog::io::CommandLine): typed values, ranges, --help, one error format.
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core/error.hpp>
#include <clog/io/command_line.hpp>

using namespace clog;
using Catch::Matchers::Contains;

namespace {

struct Settings {
  double accuracy = 1e-6;
  int frames = 24;
  std::uint64_t seed = 1;
  std::string method = "auto", input;
  clog::Vec3 box = clog::Vec3::Zero();
  std::vector<double> kappa{0.0, 0.079};
  std::vector<int> snapshots;
  bool quiet = false;
};

// Parses `args` (without the program name) into a fresh Settings; returns what parse() returned.
bool parse(std::vector<std::string> args, Settings& s) {
  io::CommandLine cli("clog_test", "A test tool.");
  cli.add("--accuracy", s.accuracy, "requested error").range(1e-12, 0.1);
  cli.add("--frames", s.frames, "frames").range(1, 10000);
  cli.add("--seed", s.seed, "seed");
  cli.add("--method", s.method, "method").choices({"auto", "direct", "fmm"});
  cli.add("--input", s.input, "input file").metavar("FILE").required();
  cli.add("--box", s.box, "box").above(0.0);
  cli.add("--kappa", s.kappa, "charge parameters").range(0.0, 1.0);
  cli.add("--snapshots", s.snapshots, "N_dep of the snapshots").range(0, 1e6);
  cli.flag("--quiet", s.quiet, "no progress");
  std::vector<const char*> argv{"clog_test"};
  for (const auto& a : args) argv.push_back(a.c_str());
  return cli.parse(int(argv.size()), argv.data());
}

std::string error_of(std::vector<std::string> args) {
  Settings s;
  try {
    parse(std::move(args), s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("typed values are read, and absent options keep their defaults") {
  Settings s;
  REQUIRE(parse({"--input", "a.csv", "--accuracy", "1e-8", "--seed", "18446744073709", "--box", "1", "2e-6", "+3",
                 "--kappa", "0.14", "--kappa", "0.035,0.107", "--snapshots=500,1000", "--quiet", "--method", "fmm"},
                s));
  CHECK(s.input == "a.csv");
  CHECK(s.accuracy == 1e-8);
  CHECK(s.frames == 24);  // default kept
  CHECK(s.seed == 18446744073709ull);
  CHECK(s.box == clog::Vec3(1, 2e-6, 3));
  CHECK(s.kappa == std::vector<double>{0.14, 0.035, 0.107});  // the first occurrence replaces the default
  CHECK(s.snapshots == std::vector<int>{500, 1000});
  CHECK(s.quiet);
  CHECK(s.method == "fmm");
}

TEST_CASE("bad values name the option, the text and the valid range") {
  // The findings of issue 15, items 13 and 15: stod's bare "error: stod" and int(NaN).
  CHECK_THAT(error_of({"--input", "a", "--accuracy", "abc"}),
             Contains("clog_test: option --accuracy: 'abc' is not a number") && Contains("[1e-12, 0.1]"));
  CHECK_THAT(error_of({"--input", "a", "--accuracy", "1e-15x"}), Contains("'1e-15x' is not a number"));
  CHECK_THAT(error_of({"--input", "a", "--accuracy", "nan"}), Contains("'nan' is not a finite number"));
  CHECK_THAT(error_of({"--input", "a", "--accuracy", "2"}),
             Contains("option --accuracy: 2 is out of range (valid: a real number in [1e-12, 0.1])"));
  CHECK_THAT(error_of({"--input", "a", "--frames", "2.7"}),
             Contains("option --frames: '2.7' is not an integer (valid: an integer in [1, 10000])"));
  CHECK_THAT(error_of({"--input", "a", "--frames", "nan"}), Contains("'nan' is not a number"));
  CHECK_THAT(error_of({"--input", "a", "--frames", "0"}), Contains("0 is out of range (valid: an integer in [1, 10000])"));
  CHECK_THAT(error_of({"--input", "a", "--frames", "99999999999999999999"}), Contains("is out of range"));
  CHECK_THAT(error_of({"--input", "a", "--seed", "-1"}), Contains("option --seed: -1 is out of range"));
  CHECK_THAT(error_of({"--input", "a", "--box", "1", "2"}), Contains("option --box: needs 3 values (X Y Z)"));
  CHECK_THAT(error_of({"--input", "a", "--box", "1", "0", "1"}), Contains("0 is out of range (valid: a real number > 0)"));
  CHECK_THAT(error_of({"--input", "a", "--kappa", "0.1,x"}), Contains("option --kappa: 'x' is not a number"));
  CHECK_THAT(error_of({"--input", "a", "--method", "pme"}),
             Contains("option --method: 'pme' is not a valid choice (valid: one of auto, direct, fmm)"));
  CHECK_THAT(error_of({"--input"}), Contains("option --input: needs 1 value (FILE)"));
  CHECK_THAT(error_of({"--input", "--quiet"}), Contains("got the option '--quiet'"));
  CHECK_THAT(error_of({"--input", "a", "--nope"}), Contains("clog_test: unknown option '--nope' (run clog_test --help"));
  CHECK_THAT(error_of({"--input", "a", "--frames", "3", "--frames", "4"}), Contains("option --frames: given twice"));
  CHECK_THAT(error_of({"--accuracy", "1e-3"}), Contains("option --input: is required"));
  CHECK_THAT(error_of({"--input", "a", "--quiet=1"}), Contains("takes 0 values"));
}

TEST_CASE("--help prints every option with its range and default, and parse() returns false") {
  Settings s;
  CHECK_FALSE(parse({"--help"}, s));
  io::CommandLine cli("clog_test", "A test tool.");
  double accuracy = 1e-6;
  cli.add("--accuracy", accuracy, "requested relative field error").range(1e-10, 1e-2);
  const std::string h = cli.help();
  CHECK_THAT(h, Contains("usage: clog_test [options]") && Contains("A test tool."));
  CHECK_THAT(h, Contains("--accuracy X") && Contains("requested relative field error"));
  CHECK_THAT(h, Contains("a real number in [1e-10, 0.01]; default 1e-06"));
  CHECK_THAT(h, Contains("-h, --help"));
}

TEST_CASE("parse_real and parse_integer read whole numbers only") {
  CHECK(io::parse_real("-1.5e-3", "x") == -1.5e-3);
  CHECK(io::parse_real("+2", "x") == 2.0);
  CHECK_THROWS_AS(io::parse_real("", "x"), Error);
  CHECK_THROWS_AS(io::parse_real("1e400", "x"), Error);
  CHECK_THROWS_AS(io::parse_real("inf", "x"), Error);
  CHECK(io::parse_integer("42", "n", 0, 100) == 42);
  CHECK_THROWS_WITH(io::parse_integer("1e3", "n", 0, 10000), Contains("'1e3' is not an integer"));
  CHECK_THROWS_WITH(io::parse_integer("101", "n", 0, 100), Contains("101 is out of range (valid: an integer in [0, 100])"));
}
