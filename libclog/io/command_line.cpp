#include "clog/io/command_line.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "clog/core/error.hpp"

namespace clog::io {

namespace {

std::string_view without_plus(std::string_view text) {
  return text.size() > 1 && text[0] == '+' ? text.substr(1) : text;
}

std::string shown(double v) { return fmt::format("{:g}", v); }

std::vector<std::string_view> split_list(std::string_view list) {
  std::vector<std::string_view> items;
  for (std::size_t at = 0; at <= list.size();) {
    const std::size_t end = std::min(list.find(',', at), list.size());
    items.push_back(list.substr(at, end - at));
    at = end + 1;
  }
  return items;
}

}  // namespace

double parse_real(std::string_view text, std::string_view what) {
  const std::string_view t = without_plus(text);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range)
    throw Error(fmt::format("{}: '{}' is out of the range of a double", what, text));
  if (ec != std::errc() || end != t.data() + t.size() || t.empty())
    throw Error(fmt::format("{}: '{}' is not a number", what, text));
  if (!std::isfinite(v)) throw Error(fmt::format("{}: '{}' is not a finite number", what, text));
  return v;
}

long long parse_integer(std::string_view text, std::string_view what, long long lo, long long hi) {
  const std::string_view t = without_plus(text);
  long long v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  const bool whole = ec == std::errc() && end == t.data() + t.size() && !t.empty();
  if (!whole && ec != std::errc::result_out_of_range) {
    double real = 0.0;  // say "not an integer" for 2.7 or 1e3, "not a number" for abc
    const auto [rend, rec] = std::from_chars(t.data(), t.data() + t.size(), real);
    const bool is_number = rec == std::errc() && rend == t.data() + t.size() && !t.empty() && std::isfinite(real);
    throw Error(fmt::format("{}: '{}' is not {} (valid: an integer in [{}, {}])", what, text,
                            is_number ? "an integer" : "a number", lo, hi));
  }
  if (ec == std::errc::result_out_of_range || v < lo || v > hi)
    throw Error(fmt::format("{}: {} is out of range (valid: an integer in [{}, {}])", what, text, lo, hi));
  return v;
}

void confirm_cost(std::string_view program, std::string_view what, double seconds, bool confirmed,
                  std::string_view confirm_option, std::string_view alternative) {
  constexpr double a_minute = 60.0;
  if (!(seconds > a_minute)) return;
  const std::string estimate = seconds < 600.0    ? fmt::format("{:.1f} minutes", seconds / 60.0)
                               : seconds < 3600.0 ? fmt::format("{:.0f} minutes", seconds / 60.0)
                                                : fmt::format("{:.1f} hours", seconds / 3600.0);
  if (!confirmed)
    throw Error(fmt::format("{}: {} would take about {} on one core; give {} to run it anyway{}", program, what,
                            estimate, confirm_option, alternative.empty() ? "" : fmt::format(", {}", alternative)));
  std::fprintf(stderr, "%s: %s: about %s on one core (%s given)\n", std::string(program).c_str(),
               std::string(what).c_str(), estimate.c_str(), std::string(confirm_option).c_str());
}

// --- Option -------------------------------------------------------------------------------------

CommandLine::Option& CommandLine::Option::range(double lo, double hi) {
  lo_ = lo;
  hi_ = hi;
  lo_open_ = false;
  if (kind_ == Kind::integer) {
    int_lo_ = std::max(int_lo_, static_cast<long long>(std::ceil(lo)));
    int_hi_ = std::min(int_hi_, static_cast<long long>(std::floor(hi)));
  }
  return *this;
}

CommandLine::Option& CommandLine::Option::above(double lo) {
  lo_ = lo;
  lo_open_ = true;
  if (kind_ == Kind::integer) int_lo_ = std::max(int_lo_, static_cast<long long>(std::floor(lo)) + 1);
  return *this;
}

CommandLine::Option& CommandLine::Option::choices(std::vector<std::string> words) {
  choices_ = std::move(words);
  return *this;
}

CommandLine::Option& CommandLine::Option::choices(std::span<const std::string_view> words) {
  return choices(std::vector<std::string>(words.begin(), words.end()));
}

CommandLine::Option& CommandLine::Option::required() {
  required_ = true;
  return *this;
}

CommandLine::Option& CommandLine::Option::metavar(std::string text) {
  metavar_ = std::move(text);
  return *this;
}

std::string CommandLine::Option::valid() const {
  switch (kind_) {
    case Kind::integer: return fmt::format("an integer in [{}, {}]", int_lo_, int_hi_);
    case Kind::text:
      return choices_.empty() ? std::string("any text") : fmt::format("one of {}", fmt::join(choices_, ", "));
    case Kind::flag: return "no value";
    case Kind::real: break;
  }
  const bool has_lo = std::isfinite(lo_), has_hi = std::isfinite(hi_);
  if (has_lo && has_hi) return fmt::format("a real number in {}{}, {}]", lo_open_ ? "(" : "[", shown(lo_), shown(hi_));
  if (has_lo) return fmt::format("a real number {} {}", lo_open_ ? ">" : ">=", shown(lo_));
  if (has_hi) return fmt::format("a real number <= {}", shown(hi_));
  return "a finite real number";
}

void CommandLine::Option::check(double v, std::string_view text) const {
  const bool ok = (lo_open_ ? v > lo_ : v >= lo_) && v <= hi_;
  if (!ok) throw Error(fmt::format("{}: {} is out of range (valid: {})", where_, text, valid()));
}

double CommandLine::Option::real(std::string_view text) const {
  double v = 0.0;
  try {
    v = parse_real(text, where_);
  } catch (const Error& e) {
    throw Error(fmt::format("{} (valid: {})", e.what(), valid()));
  }
  check(v, text);
  return v;
}

long long CommandLine::Option::integer(std::string_view text) const {
  return parse_integer(text, where_, int_lo_, int_hi_);
}

// --- CommandLine --------------------------------------------------------------------------------

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

CommandLine::Option& CommandLine::declare(std::string name, std::string help, Option::Kind kind,
                                          int values, std::string shown_default) {
  if (!name.starts_with("--") || name.size() < 3 || name.find('=') != std::string::npos)
    throw Error(fmt::format("{}: option name '{}' must start with -- and hold no '='", program_, name));
  if (find(name)) throw Error(fmt::format("{}: option {} declared twice", program_, name));
  Option& o = options_.emplace_back();
  o.where_ = fmt::format("{}: option {}", program_, name);
  o.name_ = std::move(name);
  o.help_ = std::move(help);
  o.kind_ = kind;
  o.values_ = values;
  o.default_ = std::move(shown_default);
  o.metavar_ = kind == Option::Kind::text ? "WORD" : kind == Option::Kind::integer ? "N" : "X";
  return o;
}

CommandLine::Option& CommandLine::add(std::string name, double& target, std::string help) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::real, 1, shown(target));
  o.set_ = [&target](const Option& self, const auto& v) { target = self.real(v[0]); };
  return o;
}

CommandLine::Option& CommandLine::add(std::string name, int& target, std::string help) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::integer, 1, std::to_string(target));
  o.int_lo_ = std::numeric_limits<int>::min();
  o.int_hi_ = std::numeric_limits<int>::max();
  o.set_ = [&target](const Option& self, const auto& v) { target = static_cast<int>(self.integer(v[0])); };
  return o;
}

CommandLine::Option& CommandLine::add(std::string name, std::uint64_t& target, std::string help) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::integer, 1, std::to_string(target));
  o.int_lo_ = 0;
  o.set_ = [&target](const Option& self, const auto& v) { target = static_cast<std::uint64_t>(self.integer(v[0])); };
  return o;
}

CommandLine::Option& CommandLine::add(std::string name, std::string& target, std::string help) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::text, 1, target);
  o.set_ = [&target](const Option& self, const auto& v) {
    const auto& c = self.choices_;
    if (!c.empty() && std::find(c.begin(), c.end(), v[0]) == c.end())
      throw Error(fmt::format("{}: '{}' is not a valid choice (valid: {})", self.where_, v[0], self.valid()));
    target = std::string(v[0]);
  };
  return o;
}

CommandLine::Option& CommandLine::add(std::string name, Vec3& target, std::string help) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::real, 3,
                      fmt::format("{} {} {}", shown(target[0]), shown(target[1]), shown(target[2])));
  o.metavar_ = "X Y Z";
  o.set_ = [&target](const Option& self, const auto& v) {
    for (int k = 0; k < 3; ++k) target[k] = self.real(v[k]);
  };
  return o;
}

CommandLine::Option& CommandLine::add(std::string name, std::vector<double>& target, std::string help) {
  std::vector<std::string> items;
  for (double d : target) items.push_back(shown(d));
  Option& o = declare(std::move(name), std::move(help), Option::Kind::real, 1, fmt::format("{}", fmt::join(items, ",")));
  o.list_ = true;
  o.metavar_ = "X[,X…]";
  o.clear_ = [&target] { target.clear(); };
  o.set_ = [&target](const Option& self, const auto& v) {
    for (std::string_view item : split_list(v[0])) target.push_back(self.real(item));
  };
  return o;
}

CommandLine::Option& CommandLine::add(std::string name, std::vector<int>& target, std::string help) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::integer, 1, fmt::format("{}", fmt::join(target, ",")));
  o.int_lo_ = std::numeric_limits<int>::min();
  o.int_hi_ = std::numeric_limits<int>::max();
  o.list_ = true;
  o.metavar_ = "N[,N…]";
  o.clear_ = [&target] { target.clear(); };
  o.set_ = [&target](const Option& self, const auto& v) {
    for (std::string_view item : split_list(v[0])) target.push_back(static_cast<int>(self.integer(item)));
  };
  return o;
}

CommandLine::Option& CommandLine::flag(std::string name, bool& target, std::string help, bool value) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::flag, 0, "");
  o.metavar_.clear();
  o.set_ = [&target, value](const Option&, const auto&) { target = value; };
  return o;
}

CommandLine::Option& CommandLine::add_reals(std::string name, int count, std::string help,
                                            std::function<void(const std::vector<double>&)> set) {
  Option& o = declare(std::move(name), std::move(help), Option::Kind::real, count, "");
  o.metavar_.clear();
  for (int k = 0; k < count; ++k) o.metavar_ += k ? " X" : "X";
  o.set_ = [set = std::move(set), count](const Option& self, const auto& v) {
    std::vector<double> values(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) values[std::size_t(k)] = self.real(v[std::size_t(k)]);
    set(values);
  };
  return o;
}

const CommandLine::Option* CommandLine::find(std::string_view name) const {
  for (const Option& o : options_)
    if (o.name_ == name) return &o;
  return nullptr;
}

CommandLine::Option* CommandLine::find(std::string_view name) {
  return const_cast<Option*>(std::as_const(*this).find(name));
}

bool CommandLine::given(std::string_view name) const {
  const Option* o = find(name);
  if (!o) throw Error(fmt::format("{}: given() asks for the undeclared option {}", program_, name));
  return o->given_;
}

bool CommandLine::parse(int argc, const char* const* argv) {
  for (int a = 1; a < argc; ++a) {
    std::string_view arg = argv[a];
    if (arg == "--help" || arg == "-h") {
      std::fputs(help().c_str(), stdout);
      return false;
    }
    std::string_view inline_value;  // --name=value
    bool has_inline = false;
    if (const auto eq = arg.find('='); arg.starts_with("--") && eq != std::string_view::npos) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_inline = true;
    }
    Option* found = find(arg);
    if (!found)
      throw Error(fmt::format("{}: unknown option '{}' (run {} --help for the options)", program_, arg, program_));
    Option& o = *found;
    if (o.given_ && !o.list_)
      throw Error(fmt::format("{}: given twice (give each option once)", o.where_));
    std::vector<std::string_view> values;
    if (has_inline) {
      if (o.values_ != 1) throw Error(fmt::format("{}: takes {} values, not '{}=…' (write {} {})", o.where_, o.values_, arg, arg, o.metavar_));
      values.push_back(inline_value);
    }
    while (int(values.size()) < o.values_) {
      if (a + 1 >= argc || std::string_view(argv[a + 1]).starts_with("--"))
        throw Error(fmt::format("{}: needs {} value{} ({}){}", o.where_, o.values_, o.values_ > 1 ? "s" : "",
                                o.metavar_, a + 1 < argc ? fmt::format(", got the option '{}'", argv[a + 1]) : ""));
      values.push_back(argv[++a]);
    }
    if (o.list_ && !o.given_) o.clear_();
    o.set_(o, values);
    o.given_ = true;
  }
  for (const Option& o : options_)
    if (o.required_ && !o.given_)
      throw Error(fmt::format("{}: is required ({}; run {} --help)", o.where_, o.help_, program_));
  return true;
}

std::string CommandLine::help() const {
  std::string text = fmt::format("usage: {} [options]\n\n{}\n\noptions:\n", program_, summary_);
  for (const Option& o : options_) {
    const std::string left = o.metavar_.empty() ? o.name_ : o.name_ + " " + o.metavar_;
    text += fmt::format("  {:<28} {}\n", left, o.help_);
    std::string detail;
    const auto append = [&](const std::string& part) { detail += (detail.empty() ? "" : "; ") + part; };
    if (o.kind_ != Option::Kind::flag && !(o.kind_ == Option::Kind::text && o.choices_.empty())) append(o.valid());
    if (o.required_) append("required");
    else if (!o.default_.empty()) append("default " + o.default_);
    if (o.list_) append("comma-separated, the option may be repeated");
    if (!detail.empty()) text += fmt::format("  {:<28} ({})\n", "", detail);
  }
  text += fmt::format("  {:<28} {}\n", "-h, --help", "print this help and exit");
  return text;
}

}  // namespace clog::io
