#pragma once
/// @file
/// The command line of every libclog tool, example and benchmark: typed options with ranges,
/// `--help`, and one error format. A tool declares each option once, with the variable it sets,
/// its help text and its valid values; parse() fills the variables and refuses anything else:
///
///     io::CommandLine cli("clog_field", "The Coulomb field of a set of charges.");
///     cli.add("--accuracy", o.accuracy, "requested relative field error").range(1e-10, 1e-2);
///     cli.add("--input", o.input, "CSV file with columns x,y,z,q[,r]").metavar("FILE").required();
///     if (!cli.parse(argc, argv)) return 0;  // --help was printed
///
/// Errors are clog::Error, "<program>: option <name>: '<text>' is <problem> (valid: <range>)".
/// A real must be a complete, finite number ("1e-15x", "nan" and "inf" are refused); an integer
/// must be written as one ("2.7" and "1e3" are refused) and fit its type.

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "clog/core/vec3.hpp"

namespace clog::io {

/// Reads a complete, finite real from `text`; clog::Error naming `what` otherwise.
double parse_real(std::string_view text, std::string_view what);
/// Reads a complete integer in [lo, hi] from `text`; clog::Error naming `what` otherwise.
long long parse_integer(std::string_view text, std::string_view what, long long lo, long long hi);

/// Before work estimated to take `seconds` (e.g. an O(N²) sum): above a minute, prints the estimate
/// on stderr when `confirmed`, and otherwise throws clog::Error saying what would take how long,
/// the option that confirms it (`confirm_option`) and the way out (`alternative`).
void confirm_cost(std::string_view program, std::string_view what, double seconds, bool confirmed,
                  std::string_view confirm_option, std::string_view alternative = {});

class CommandLine {
 public:
  /// One declared option. Its modifiers return *this, so they chain after CommandLine::add().
  class Option {
   public:
    /// Valid values lo <= v <= hi (numeric options; each value of a multi-value option).
    Option& range(double lo, double hi);
    /// Valid values v > lo (keeping the upper end of an earlier range()): e.g. a positive length,
    /// or range(0, 1).above(0) for (0, 1].
    Option& above(double lo);
    /// Valid values are exactly these words (text options).
    Option& choices(std::vector<std::string> words);
    Option& choices(std::span<const std::string_view> words);
    /// parse() refuses a command line without this option.
    Option& required();
    /// The placeholder of the value(s) in --help, e.g. "FILE" or "LX LY LZ".
    Option& metavar(std::string text);

   private:
    friend class CommandLine;
    enum class Kind { real, integer, text, flag };
    std::string name_, where_, help_, metavar_, default_;
    Kind kind_ = Kind::real;
    int values_ = 1;          // values after the name, per occurrence
    bool list_ = false;       // comma-separated values, repeatable (appends)
    bool required_ = false, given_ = false;
    double lo_ = -std::numeric_limits<double>::infinity(), hi_ = std::numeric_limits<double>::infinity();
    bool lo_open_ = false;
    long long int_lo_ = std::numeric_limits<long long>::min(), int_hi_ = std::numeric_limits<long long>::max();
    std::vector<std::string> choices_;
    std::function<void(const Option&, const std::vector<std::string_view>&)> set_;
    std::function<void()> clear_;  // lists: the first occurrence replaces the default
    std::string valid() const;     // "a real number in [lo, hi]", …
    void check(double v, std::string_view text) const;
    double real(std::string_view text) const;
    long long integer(std::string_view text) const;
  };

  /// `program` names the tool in errors and in --help; `summary` is --help's first paragraph.
  CommandLine(std::string program, std::string summary);

  /// Declares an option that sets `target` (which keeps its value when the option is absent and
  /// is shown as the default). The type of the target decides how the value is read: a real,
  /// an integer, a word, three reals (Vec3) or a list (comma-separated, the option repeatable).
  Option& add(std::string name, double& target, std::string help);
  Option& add(std::string name, int& target, std::string help);
  Option& add(std::string name, std::uint64_t& target, std::string help);
  Option& add(std::string name, std::string& target, std::string help);
  Option& add(std::string name, Vec3& target, std::string help);
  Option& add(std::string name, std::vector<double>& target, std::string help);
  Option& add(std::string name, std::vector<int>& target, std::string help);
  /// Declares a switch without a value: `target = value` when given.
  Option& flag(std::string name, bool& target, std::string help, bool value = true);
  /// Declares an option of `count` reals (each checked against the option's range) handed to
  /// `set` in order, e.g. a box's six bounds.
  Option& add_reals(std::string name, int count, std::string help,
                    std::function<void(const std::vector<double>&)> set);

  /// Reads argv[1…]. Returns false if --help (or -h) was given: the help is printed on stdout
  /// and nothing else is read. Throws clog::Error for an unknown option, a missing or bad value,
  /// a value out of range or a missing required option.
  bool parse(int argc, const char* const* argv);
  bool parse(int argc, char** argv) { return parse(argc, const_cast<const char* const*>(argv)); }
  /// Whether the option was on the command line (after parse()).
  bool given(std::string_view name) const;
  /// The text --help prints: usage, summary, then each option with its values, range and default.
  std::string help() const;
  const std::string& program() const { return program_; }

 private:
  Option& declare(std::string name, std::string help, Option::Kind kind, int values, std::string shown_default);
  const Option* find(std::string_view name) const;
  Option* find(std::string_view name);
  std::string program_, summary_;
  std::deque<Option> options_;  // a deque: add() hands out references that must stay valid
};

}  // namespace clog::io
