// The bonds' state file of bond_style bondlaw (integrations/lammps/README.md,
// "The state file"): text, one bond a line in atom-ID order, each line the
// library's text checkpoint line (checkpoint.hpp: write_text_contact,
// read_text_contact) with the atom IDs, the bond type and Hb in front.
// Without LAMMPS: bondlaw/write_state and bondlaw/read_state
// (state_bondlaw.cpp) and the converter tools/lammps_state.cpp share it.
//
//   bondlaw-state 1
//   layout <the checkpoint's layout tag>
//   step N                                  (optional: the step it was written at)
//   time_step DT                            (optional) [s]
//   bond_style youngs E stiffness_ratio XI friction MU contact_size BC crushing FC crushed_fn F flush N
//   bond_coeff T Eb nu_b sigma_c sigma_t beta_b     (or: bond_coeff T post_failure; every type once)
//   fix ID STYLE N v1 ... vN                (optional: a bondlaw fix's restart values)
//   bonds COUNT
//   atom1 atom2 type Hb contact <state fields> | <bond constants>
//   atom1 atom2 type unformed               (a bond not computed yet: formed at its first step)
//
// '#' starts a comment line before `bonds`. Errors are std::invalid_argument
// naming the file, the line and the field.
#pragma once

#include <bondlaw/bondlaw.hpp>
#include <bondlaw/checkpoint.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <istream>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace bondlaw_state {

// bond_style bondlaw's feature set (state_bondlaw.cpp checks that they agree).
constexpr bondlaw::Features features = bondlaw::full_model_with_energy;
using State = bondlaw::ContactState<double, features>;
using Constants = bondlaw::BondConstants<double, features>;

inline constexpr const char *format_line = "bondlaw-state 1";
inline constexpr std::array<const char *, 7> settings_names = {
    "youngs", "stiffness_ratio", "friction", "contact_size", "crushing", "crushed_fn", "flush"};
inline constexpr std::array<const char *, 5> coefficient_names = {"Eb", "nu_b", "sigma_c", "sigma_t", "beta_b"};

inline std::string layout() { return bondlaw::layout_tag<double, features>(); }

// A fix's values as its restart file holds them (fix bondlaw/walls: positions, speeds, controls, targets).
struct FixValues {
  std::string id, style;
  std::vector<double> values;
  std::size_t line = 0;
};

struct Header {
  std::string layout = bondlaw_state::layout();
  long long step = -1;                                     // -1: not given
  double time_step = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
  std::array<double, 7> settings{};                       // bond_style's, in settings_names order
  std::map<int, std::array<double, 6>> coefficients;       // by type: Eb nu_b sigma_c sigma_t beta_b post_failure
  std::vector<FixValues> fixes;
  std::size_t bonds = 0;
};

struct Bond {
  long long atom1 = 0, atom2 = 0;  // atom1 < atom2: the state is that of sphere 1 = atom1
  int type = 0;
  double gap = 0;       // Hb [m]
  bool formed = false;  // false: "unformed", state and constants zero
  State state{};
  Constants constants{};
  std::size_t line = 0;
};

namespace detail {

inline std::string number_text(double v, bool full) {
  char buffer[64];
  const auto r = full ? std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 17)
                      : std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

inline std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

}  // namespace detail

class Reader {
 public:
  Reader(std::istream &in, std::string name) : in_(in), name_(std::move(name)) {}

  // The lines up to and with `bonds COUNT`, checked.
  Header read_header() {
    Header h;
    std::string line;
    if (!next_line(line)) fail("empty file, expected '" + std::string(format_line) + "'");
    if (!line.empty() && line.back() == '\r')
      fail("the file has Windows (CRLF) line endings; state files end their lines with LF only (dos2unix)");
    if (line != format_line) fail("expected '" + std::string(format_line) + "', got '" + line + "'");
    bool have_layout = false, have_settings = false;
    std::map<int, std::size_t> coefficient_lines;
    while (true) {
      if (!next_line(line)) fail("missing, expected 'bonds COUNT' (the file ends in its header)");
      const auto w = detail::words(line);
      if (w.empty() || w[0][0] == '#') continue;
      const std::string_view key = w[0];
      if (key == "layout") {
        const std::size_t tag = line.find("layout") + 6;  // the rest of the line (the tag holds spaces)
        h.layout = tag < line.size() ? line.substr(tag + 1) : std::string();
        if (h.layout != layout())
          fail("the layout differs from this build's (another number type, feature set or version)\n  file:  " +
               h.layout + "\n  build: " + layout());
        have_layout = true;
      } else if (key == "step") {
        expect_count(w, 2, "step N");
        h.step = integer(w[1], "step", 0, std::numeric_limits<long long>::max());
      } else if (key == "time_step") {
        expect_count(w, 2, "time_step DT");
        h.time_step = number(w[1], "time_step");
        if (!(h.time_step > 0)) fail("field time_step = " + std::string(w[1]) + " is out of range (0, inf) s");
      } else if (key == "bond_style") {
        expect_count(w, 1 + 2 * settings_names.size(), "bond_style youngs E stiffness_ratio XI ... flush N");
        for (std::size_t k = 0; k < settings_names.size(); ++k) {
          if (w[1 + 2 * k] != settings_names[k])
            fail("field " + std::to_string(2 + 2 * k) + ": expected '" + settings_names[k] + "', got '" +
                 std::string(w[1 + 2 * k]) + "'");
          h.settings[k] = number(w[2 + 2 * k], settings_names[k]);
        }
        have_settings = true;
      } else if (key == "bond_coeff") {
        if (w.size() != 3 && w.size() != 7) fail("expected 'bond_coeff T Eb nu_b sigma_c sigma_t beta_b' or 'bond_coeff T post_failure'");
        const int type = int(integer(w[1], "T (bond type)", 1, 1 << 20));
        if (const auto seen = coefficient_lines.find(type); seen != coefficient_lines.end())
          fail("bond type " + std::to_string(type) + " is given again (first on line " + std::to_string(seen->second) +
               ")");
        coefficient_lines[type] = line_;
        std::array<double, 6> row{};
        if (w.size() == 3) {
          if (w[2] != "post_failure") fail("field 3: expected 'post_failure', got '" + std::string(w[2]) + "'");
          row[5] = 1;
        } else {
          for (std::size_t k = 0; k < coefficient_names.size(); ++k) row[k] = number(w[2 + k], coefficient_names[k]);
        }
        h.coefficients[type] = row;
      } else if (key == "fix") {
        if (w.size() < 4) fail("expected 'fix ID STYLE N v1 ... vN'");
        FixValues f{std::string(w[1]), std::string(w[2]), {}, line_};
        const auto n = std::size_t(integer(w[3], "N (values)", 0, 1 << 20));
        if (w.size() != 4 + n)
          fail("fix " + f.id + ": " + std::to_string(n) + " values announced, " + std::to_string(w.size() - 4) +
               " given");
        for (std::size_t k = 0; k < n; ++k) f.values.push_back(number(w[4 + k], "value " + std::to_string(k + 1)));
        h.fixes.push_back(std::move(f));
      } else if (key == "bonds") {
        expect_count(w, 2, "bonds COUNT");
        h.bonds = std::size_t(integer(w[1], "COUNT", 0, std::numeric_limits<long long>::max()));
        break;
      } else {
        fail("unknown keyword '" + std::string(key) +
             "'; expected layout, step, time_step, bond_style, bond_coeff, fix or bonds");
      }
    }
    if (!have_layout) fail("no 'layout' line before 'bonds'");
    if (!have_settings) fail("no 'bond_style' line before 'bonds'");
    if (h.coefficients.empty()) fail("no 'bond_coeff' line before 'bonds'");
    header_ = h;
    return h;
  }

  // The next bond line into b; false after the last one (nothing may follow it).
  bool next(Bond &b) {
    std::string line;
    if (read_ == header_.bonds) {
      while (next_line(line))
        if (!detail::words(line).empty())
          fail("a line after the " + std::to_string(header_.bonds) + " bonds that 'bonds' announces");
      return false;
    }
    if (!next_line(line))
      fail("missing, " + std::to_string(header_.bonds) + " bonds announced, " + std::to_string(read_) +
           " given (a truncated file?)");
    ++read_;
    const std::string_view text = line;
    const auto w = detail::words(text);
    if (w.size() < 4) fail("expected 'atom1 atom2 type Hb contact ...' or 'atom1 atom2 type unformed'");
    b = Bond{};
    b.line = line_;
    const long long top = std::numeric_limits<std::int32_t>::max();
    b.atom1 = integer(w[0], "atom1", 1, top);
    b.atom2 = integer(w[1], "atom2", 1, top);
    if (b.atom1 >= b.atom2)
      fail("atom1 = " + std::string(w[0]) + " must be below atom2 = " + std::string(w[1]) +
           " (the state is that of sphere 1, the smaller atom ID)");
    b.type = int(integer(w[2], "type", 1, 1 << 20));
    if (!header_.coefficients.count(b.type)) fail("field type = " + std::to_string(b.type) + ": no bond_coeff line for it");
    const std::uint64_t key = (std::uint64_t(b.atom1) << 32) | std::uint64_t(b.atom2);
    if (const auto seen = line_of_.find(key); seen != line_of_.end())
      fail("the bond " + std::to_string(b.atom1) + "-" + std::to_string(b.atom2) + " is given again (first on line " +
           std::to_string(seen->second) + ")");
    line_of_[key] = line_;
    if (w[3] == "unformed") {
      if (w.size() != 4) fail("nothing may follow 'unformed'");
      return true;
    }
    b.gap = number(w[3], "Hb");
    if (!(b.gap >= 0)) fail("field Hb = " + std::string(w[3]) + " is out of range [0, inf) m");
    b.formed = true;
    bondlaw::read_text_contact<double, features>(text.substr(std::size_t(w[4].data() - text.data())), where(),
                                                 b.state, b.constants);
    return true;
  }

  std::size_t line() const { return line_; }
  [[noreturn]] void fail(const std::string &what) const { throw std::invalid_argument(where() + ": " + what); }

 private:
  std::string where() const { return name_ + " line " + std::to_string(line_); }
  bool next_line(std::string &line) {
    if (!std::getline(in_, line)) {
      if (in_.bad()) fail("cannot be read");
      return false;
    }
    ++line_;
    return true;
  }
  void expect_count(const std::vector<std::string_view> &w, std::size_t n, const char *form) const {
    if (w.size() != n) fail(std::string("expected '") + form + "'");
  }
  double number(std::string_view w, const std::string &field) const {
    double v = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(v))
      fail("field " + field + ": expected a finite number, got '" + std::string(w) + "'");
    return v;
  }
  long long integer(std::string_view w, const std::string &field, long long low, long long high) const {
    long long v = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size())
      fail("field " + field + ": expected an integer, got '" + std::string(w) + "'");
    if (v < low || v > high)
      fail("field " + field + " = " + std::string(w) + " is out of range [" + std::to_string(low) + ", " +
           std::to_string(high) + "]");
    return v;
  }

  std::istream &in_;
  std::string name_;
  std::size_t line_ = 0, read_ = 0;
  Header header_;
  std::unordered_map<std::uint64_t, std::size_t> line_of_;
};

// Everything up to and with `bonds COUNT`; the caller checks the stream.
inline void write_header(std::ostream &out, const Header &h) {
  out << format_line << '\n'
      << "# bond_style bondlaw's bonds (integrations/lammps/README.md, \"The state file\"): a line per bond, "
         "atom1 atom2 type Hb, then the library's text checkpoint line of its state and constants\n"
      << "layout " << h.layout << '\n';
  if (h.step >= 0) out << "step " << h.step << '\n';
  if (std::isfinite(h.time_step)) out << "time_step " << detail::number_text(h.time_step, false) << '\n';
  out << "bond_style";
  for (std::size_t k = 0; k < settings_names.size(); ++k)
    out << ' ' << settings_names[k] << ' ' << detail::number_text(h.settings[k], false);
  out << '\n';
  for (const auto &[type, row] : h.coefficients) {
    out << "bond_coeff " << type;
    if (row[5] != 0) out << " post_failure";
    else
      for (std::size_t k = 0; k < coefficient_names.size(); ++k) out << ' ' << detail::number_text(row[k], false);
    out << '\n';
  }
  for (const FixValues &f : h.fixes) {
    out << "fix " << f.id << ' ' << f.style << ' ' << f.values.size();
    for (const double v : f.values) out << ' ' << detail::number_text(v, true);
    out << '\n';
  }
  out << "bonds " << h.bonds << '\n';
}

// One bond line with its newline.
inline void write_bond(std::ostream &out, const Bond &b) {
  out << b.atom1 << ' ' << b.atom2 << ' ' << b.type << ' ';
  if (!b.formed) {
    out << "unformed\n";
    return;
  }
  out << detail::number_text(b.gap, true) << ' ';
  bondlaw::write_text_contact<double, features>(out, b.state, b.constants);
  out << '\n';
}

}  // namespace bondlaw_state
