// The command lines of the project's programs: "--name value" (or
// "--name=value") options and positional arguments, parsed strictly. Every
// number must be the whole token, finite and in its stated range; integer
// options take exact integers only (4e4 is 40000, 1.5 and 1e30 are errors);
// an unknown option, a missing value or an option given twice is named in
// the error. `--help` prints every option with its unit, range and default.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace cli {

// A mistake on the command line (the program exits with status 2).
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The shortest text that reads back as `v`.
inline std::string format_number(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc{} ? std::string(buffer, end) : std::to_string(v);
}

// An interval of admissible values; open or closed at each end.
struct Range {
  double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
  bool low_open = true, high_open = true;

  bool contains(double v) const {
    return (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
  }
  std::string text() const {
    const auto end = [](double x) { return std::isinf(x) ? std::string(x < 0 ? "-inf" : "inf") : format_number(x); };
    return std::string(low_open ? "(" : "[") + end(low) + ", " + end(high) + (high_open ? ")" : "]");
  }
};
inline Range positive() { return {0, std::numeric_limits<double>::infinity(), true, true}; }
inline Range non_negative() { return {0, std::numeric_limits<double>::infinity(), false, true}; }
inline Range any_finite() { return {}; }
inline Range closed(double low, double high) { return {low, high, false, false}; }
inline Range open_closed(double low, double high) { return {low, high, true, false}; }
inline Range closed_open(double low, double high) { return {low, high, false, true}; }

// `text` as a finite number, the whole of it ("1e-4abc", "nan", "" fail).
inline double parse_real(std::string_view text, const std::string& what) {
  double v = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  if (!text.empty() && *first == '+') ++first;  // from_chars takes no leading '+'
  const auto [end, ec] = std::from_chars(first, last, v);
  if (text.empty() || ec == std::errc::invalid_argument || end != last)
    throw UsageError(what + " expects a number, got '" + std::string(text) + "'");
  if (ec == std::errc::result_out_of_range || !std::isfinite(v))
    throw UsageError(what + " = " + std::string(text) + " is not a finite number");
  return v;
}

// `text` as an exact integer: decimal digits, or a number such as 4e4 whose
// value is a whole number that `Int` holds.
template <class Int>
Int parse_integer(std::string_view text, const std::string& what) {
  Int v = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  if (!text.empty() && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (!text.empty() && ec == std::errc{} && end == last) return v;
  if (ec == std::errc::result_out_of_range && end == last)
    throw UsageError(what + " = " + std::string(text) + " is out of range for an integer");
  double real = 0;
  try {
    real = parse_real(text, what);
  } catch (const UsageError&) {
    throw UsageError(what + " expects an integer, got '" + std::string(text) + "'");
  }
  if (real != std::floor(real)) throw UsageError(what + " expects an integer, got '" + std::string(text) + "'");
  // Both ends as doubles: the upper one rounds up to 2^63 for a 64-bit Int, itself out of range.
  if (!(real >= double(std::numeric_limits<Int>::min()) && real < double(std::numeric_limits<Int>::max())))
    throw UsageError(what + " = " + std::string(text) + " is out of range for an integer");
  return static_cast<Int>(real);
}

class OptionParser {
 public:
  OptionParser(std::string program, std::string summary) : program_(std::move(program)), summary_(std::move(summary)) {}

  const std::string& program() const { return program_; }

  // A real-valued option: `value` holds the default and takes the parsed value.
  OptionParser& real(const std::string& name, double& value, const std::string& unit, const std::string& help,
                     Range range) {
    return add(name, "X", help, unit, range.text(), format_number(value), [&value, range, name](std::string_view t) {
      const double v = parse_real(t, name);
      if (!range.contains(v))
        throw UsageError(name + " = " + std::string(t) + " is out of range; valid range: " + range.text());
      value = v;
    });
  }

  // A real option with no default value; `default_text` says what happens without it.
  OptionParser& real(const std::string& name, std::optional<double>& value, const std::string& unit,
                     const std::string& help, Range range, const std::string& default_text) {
    return add(name, "X", help, unit, range.text(), default_text, [&value, range, name](std::string_view t) {
      const double v = parse_real(t, name);
      if (!range.contains(v))
        throw UsageError(name + " = " + std::string(t) + " is out of range; valid range: " + range.text());
      value = v;
    });
  }

  // An integer option within [low, high].
  template <class Int>
  OptionParser& integer(const std::string& name, Int& value, const std::string& unit, const std::string& help,
                        Int low, Int high) {
    std::string range = "[";  // appended piece by piece: GCC 12 warns (-Wrestrict) falsely on "[" + std::string
    range.append(std::to_string(low)).append(", ").append(std::to_string(high)).append("], an integer");
    return add(name, "N", help, unit, range, std::to_string(value), [&value, low, high, name, range](std::string_view t) {
      const Int v = parse_integer<Int>(t, name);
      if (v < low || v > high)
        throw UsageError(name + " = " + std::string(t) + " is out of range; valid range: " + range);
      value = v;
    });
  }

  // A comma-separated list of reals, each in `range`.
  OptionParser& real_list(const std::string& name, std::vector<double>& values, const std::string& unit,
                          const std::string& help, Range range) {
    std::string shown;
    for (double v : values) shown.append(shown.empty() ? "" : ",").append(format_number(v));
    return add(name, "X,Y,...", help, unit, std::string("each in ").append(range.text()), shown, [&values, range, name](std::string_view t) {
      std::vector<double> parsed;
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = t.find(',', start);
        const std::string_view item = t.substr(start, comma == std::string_view::npos ? t.npos : comma - start);
        const double v = parse_real(item, name);
        if (!range.contains(v))
          throw UsageError(name + ": " + std::string(item) + " is out of range; valid range: " + range.text());
        parsed.push_back(v);
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      values = std::move(parsed);
    });
  }

  // One of a fixed set of words.
  OptionParser& choice(const std::string& name, std::string& value, const std::string& help,
                       const std::vector<std::string>& choices) {
    std::string all;
    for (const auto& c : choices) all.append(all.empty() ? "" : "|").append(c);
    return add(name, all, help, "", "", value, [&value, choices, name, all](std::string_view t) {
      if (std::find(choices.begin(), choices.end(), t) == choices.end())
        throw UsageError(name + " = '" + std::string(t) + "' is not one of " + all);
      value = std::string(t);
    });
  }

  // A file or directory name (not empty).
  OptionParser& path(const std::string& name, std::string& value, const std::string& help,
                     const std::string& default_text = "") {
    return add(name, "PATH", help, "", "", default_text.empty() ? value : default_text,
               [&value, name](std::string_view t) {
                 if (t.empty()) throw UsageError(name + " expects a path, got ''");
                 value = std::string(t);
               });
  }

  // A positional argument; an optional one keeps `value` when it is left out.
  OptionParser& positional(const std::string& name, std::string& value, const std::string& help,
                           bool required = true) {
    positionals_.push_back({name, help, required, [&value](std::string_view t) { value = std::string(t); }});
    return *this;
  }

  // Parses argv. Returns false when --help was asked for (the help is printed
  // and the program should exit with status 0). Throws UsageError.
  bool parse(int argc, char** argv) {
    std::vector<bool> seen(options_.size(), false);
    std::size_t next_positional = 0;
    for (int i = 1; i < argc; ++i) {
      std::string_view arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::fputs(help().c_str(), stdout);
        return false;
      }
      if (arg.substr(0, 2) != "--") {
        if (next_positional >= positionals_.size()) throw UsageError("unexpected argument '" + std::string(arg) + "'");
        positionals_[next_positional++].set(arg);
        continue;
      }
      std::string_view name = arg, value;
      bool has_value = false;
      if (const std::size_t equals = arg.find('='); equals != std::string_view::npos) {
        name = arg.substr(0, equals);
        value = arg.substr(equals + 1);
        has_value = true;
      }
      const auto it = std::find_if(options_.begin(), options_.end(), [&](const Option& o) { return o.name == name; });
      if (it == options_.end()) throw UsageError("unknown option " + std::string(name));
      const auto index = std::size_t(it - options_.begin());
      if (seen[index]) throw UsageError("option " + std::string(name) + " is given twice");
      seen[index] = true;
      if (!has_value) {
        // The next token is the value, unless it is another option (a negative number starts with one '-').
        if (i + 1 >= argc || std::string_view(argv[i + 1]).substr(0, 2) == "--")
          throw UsageError("missing value after " + std::string(name));
        value = argv[++i];
      }
      it->set(value);
    }
    if (next_positional < positionals_.size() && positionals_[next_positional].required)
      throw UsageError("missing argument " + positionals_[next_positional].name);
    return true;
  }

  std::string help() const {
    std::string h = "usage: " + program_ + (options_.empty() ? "" : " [options]");
    for (const auto& p : positionals_) h += p.required ? " " + p.name : " [" + p.name + "]";
    h += "\n" + summary_ + "\n";
    if (!positionals_.empty()) {
      h += "\narguments:\n";
      for (const auto& p : positionals_) h += "  " + p.name + "\n      " + p.help + "\n";
    }
    h += "\noptions:\n";
    for (const auto& o : options_) {
      h += "  " + o.name + " " + o.metavar + "\n      " + o.help;
      if (!o.unit.empty()) h += " [" + o.unit + "]";
      if (!o.range.empty()) h += "; range " + o.range;
      h += "; default: " + (o.default_text.empty() ? std::string("none") : o.default_text) + "\n";
    }
    h += "  --help\n      print this help and exit\n";
    return h;
  }

 private:
  struct Option {
    std::string name, metavar, help, unit, range, default_text;
    std::function<void(std::string_view)> set;
  };
  struct Positional {
    std::string name, help;
    bool required;
    std::function<void(std::string_view)> set;
  };

  OptionParser& add(const std::string& name, const std::string& metavar, const std::string& help,
                    const std::string& unit, const std::string& range, const std::string& default_text,
                    std::function<void(std::string_view)> set) {
    options_.push_back({name, metavar, help, unit, range, default_text, std::move(set)});
    return *this;
  }

  std::string program_, summary_;
  std::vector<Option> options_;
  std::vector<Positional> positionals_;
};

}  // namespace cli
