// Checkpoints of contact storage. The state's layout depends on the number
// type and the feature set, so every checkpoint starts with a layout tag
// derived from the field tables (state.hpp, bond.hpp): the number type, the
// byte order, the features and each kept field with its kind. A checkpoint
// whose tag differs from this build's is refused with both tags in the
// message, never misread.
//
//   save_contacts(out, contacts, CheckpointFormat::binary);   // or ::text
//   load_contacts(in, contacts);                              // the format is in the file
//
// Binary: the tag line, a count line, then the columns of ContactArrays as
// they lie in memory (the native byte order is in the tag). Text: the tag
// line, a count line, then one line per contact, the fields in table order
// at full precision (max_digits10: every number read back bit for bit).
// Every write is checked: a full disk is an exception, never a short file.
#pragma once

#include <bit>
#include <cmath>
#include <charconv>
#include <cstdint>
#include <istream>
#include <limits>
#include <optional>
#include <sstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "batch.hpp"
#include "bond.hpp"
#include "features.hpp"
#include "state.hpp"

namespace bondlaw {

enum class CheckpointFormat { binary, text };

namespace detail {

template <class T>
constexpr const char* scalar_name() {
  if constexpr (std::is_same_v<T, float>) return "float";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else return "long double";
}

// The kind of one field's value: how many numbers of T, or one byte.
template <class T, class V>
std::string field_kind() {
  if constexpr (std::is_same_v<V, T>) return "s";
  else if constexpr (std::is_same_v<V, Vec3<T>>) return "v3";
  else if constexpr (std::is_same_v<V, BondStrength<T>>) return "s4";
  else if constexpr (std::is_same_v<V, BondKind>) return "kind";
  else if constexpr (std::is_same_v<V, bool>) return "bool";
  else static_assert(sizeof(V) == 0, "a field of a kind the checkpoint does not know");
}

template <class T, class Visit>
void for_each_number(Visit&& visit, T& v) { visit(v); }
template <class T, class Visit>
void for_each_number(Visit&& visit, Vec3<T>& v) { visit(v.x), visit(v.y), visit(v.z); }
template <class T, class Visit>
void for_each_number(Visit&& visit, BondStrength<T>& v) {
  visit(v.Rnc), visit(v.Rnt), visit(v.inv_normal_range), visit(v.inv_moment_range);
}

inline void check_written(std::ostream& out, const char* what) {
  if (!out) throw std::runtime_error(std::string("checkpoint: writing ") + what + " failed (disk full?)");
}

[[noreturn]] inline void malformed(std::size_t line, const std::string& what) {
  throw std::invalid_argument("checkpoint line " + std::to_string(line) + ": " + what);
}

}  // namespace detail

// Which features are on, by name ("rolling twisting bonds ..."; "none").
inline std::string feature_names(Features f) {
  std::string s;
  const auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!s.empty()) s += ' ';
    s += name;  // appended, not "x" + std::string: GCC 12's false -Wrestrict (PR 105329) under target_clones
  };
  add(f.rolling, "rolling");
  add(f.twisting, "twisting");
  add(f.bonds, "bonds");
  add(f.serial, "serial");
  add(f.modification1, "modification1");
  add(f.modification2, "modification2");
  add(f.diagnostics, "diagnostics");
  add(f.energy, "energy");
  return s.empty() ? "none" : s;
}

// One line that names the layout of ContactArrays<T, F> (and of one
// ContactState<T, F> and BondConstants<T, F>): equal tags, equal layouts.
template <class T, Features F = full_model>
std::string layout_tag() {
  std::string tag = std::string("bondlaw-contacts 1; scalar ") + detail::scalar_name<T>() + " " +
                    std::to_string(sizeof(T)) + (std::endian::native == std::endian::little ? " little" : " big") +
                    "; features " + feature_names(F) + "; state";
  ContactState<T, F> s{};
  for_each_state_field(
      [&](const char* name, auto& v) { tag += std::string(" ") + name + ":" + detail::field_kind<T, std::remove_cvref_t<decltype(v)>>(); },
      s);
  tag += "; bond";
  if constexpr (F.bonds) {
    BondConstants<T, F> b{};
    for_each_bond_field(
        [&](const char* name, auto& v) { tag += std::string(" ") + name + ":" + detail::field_kind<T, std::remove_cvref_t<decltype(v)>>(); },
        b);
  } else {
    tag += " none";
  }
  return tag;
}

// One contact as the fields of a text checkpoint's line, "contact s1 s2 ...
// | b1 b2 ..." (the bond constants only where the features keep bonds), no
// newline: the state fields, then the constants, in table order, kinds and
// flags as integers, numbers at max_digits10 (read back bit for bit).
// Hosts whose files add columns of their own (the LAMMPS state file: atom
// IDs) write and read a contact's fields with this and read_text_contact.
template <class T, Features F>
void write_text_contact(std::ostream& out, const ContactState<T, F>& state, const BondConstants<T, F>& bond) {
  char buffer[64];
  const auto number = [&](auto v) {
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general,
                                 std::numeric_limits<decltype(v)>::max_digits10);
    out << ' ';
    out.write(buffer, r.ptr - buffer);
  };
  const auto write_field = [&](const char*, auto& v) {
    using V = std::remove_cvref_t<decltype(v)>;
    if constexpr (std::is_same_v<V, BondKind>) out << ' ' << int(v);
    else if constexpr (std::is_same_v<V, bool>) out << ' ' << (v ? 1 : 0);
    else detail::for_each_number<T>(number, v);
  };
  ContactState<T, F> s = state;
  out << "contact";
  for_each_state_field(write_field, s);
  if constexpr (F.bonds) {
    BondConstants<T, F> b = bond;
    out << " |";
    for_each_bond_field(write_field, b);
  }
}

template <class T, Features F>
void save_contacts(std::ostream& out, const ContactArrays<T, F>& contacts,
                   CheckpointFormat format = CheckpointFormat::binary) {
  const std::size_t n = contacts.size();
  out << layout_tag<T, F>() << '\n'
      << (format == CheckpointFormat::binary ? "binary " : "text ") << n << '\n';
  detail::check_written(out, "the header");
  if (format == CheckpointFormat::binary) {
    contacts.for_each_column_buffer(
        [&](const T* c) { out.write(reinterpret_cast<const char*>(c), std::streamsize(n * sizeof(T))); },
        [&](const std::uint8_t* c) { out.write(reinterpret_cast<const char*>(c), std::streamsize(n)); });
    detail::check_written(out, "the columns");
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const ContactState<T, F> s = contacts.state(i);
      if constexpr (F.bonds) write_text_contact<T, F>(out, s, contacts.bond(i));
      else write_text_contact<T, F>(out, s, BondConstants<T, F>{});
      out << '\n';
      detail::check_written(out, "a contact");
    }
  }
  out.flush();
  detail::check_written(out, "the checkpoint");
}

namespace detail {

// The bytes from the read position to the end of a seekable stream; none for a pipe.
inline std::optional<std::uintmax_t> bytes_left(std::istream& in) {
  const std::istream::pos_type here = in.tellg();
  if (here == std::istream::pos_type(-1)) {
    in.clear();
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const std::istream::pos_type end = in.tellg();
  in.clear();
  in.seekg(here);
  if (end == std::istream::pos_type(-1) || end < here || !in) {
    in.clear();
    return std::nullopt;
  }
  return std::uintmax_t(end - here);
}

// What a loaded contact's numbers may be: finite (a step from a non-finite
// state never recovers), and the bond constants not negative (stiffnesses,
// strengths, their inverses, a radius). `where` names the line (text) or
// the contact (binary), e.g. "checkpoint line 3".
template <class T, Features F>
void check_loaded_numbers(const ContactState<T, F>& s, const BondConstants<T, F>* b, const std::string& where) {
  const auto check = [&](bool non_negative) {
    return [&, non_negative](const char* name, const auto& v) {
      using V = std::remove_cvref_t<decltype(v)>;
      if constexpr (!std::is_enum_v<V> && !std::is_same_v<V, bool>) {
        V copy = v;
        for_each_number<T>(
            [&](const T& x) {
              if (std::isfinite(x) && !(non_negative && x < T(0))) return;
              char buffer[64];
              const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
              throw std::invalid_argument(where + ": field " + name + " = " +
                                          std::string(buffer, r.ptr) + " is out of range " +
                                          (non_negative ? "[0, inf), finite" : "(-inf, inf), finite"));
            },
            copy);
      }
    };
  };
  for_each_state_field(check(false), s);
  if (b) for_each_bond_field(check(true), *b);
}

// The byte columns as loaded, before they are read as kinds and flags (a
// flag byte 7 would read as true): each a value of its field.
template <class T, Features F>
void check_byte_columns(const ContactView<T, F>& v, std::size_t n) {
  const auto check = [&](const char* name, const std::uint8_t* column, int limit) {
    for (std::size_t i = 0; column && i < n; ++i)
      if (column[i] > limit)
        throw std::invalid_argument("checkpoint contact " + std::to_string(i) + ": field " + name + " = " +
                                    std::to_string(int(column[i])) + " is out of range [0, " + std::to_string(limit) +
                                    "]");
  };
#define BONDLAW_CHECK_BYTES(name, type, enabled, ...) \
  if constexpr ((enabled) && Columns<type, T>::bytes) check(#name, v.states.name, largest_byte_value<type>());
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_CHECK_BYTES)
#undef BONDLAW_CHECK_BYTES
#define BONDLAW_CHECK_BYTES(name, type, enabled, ...) \
  if constexpr ((enabled) && F.bonds && Columns<type, T>::bytes) check(#name, v.bonds.name, largest_byte_value<type>());
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_CHECK_BYTES)
#undef BONDLAW_CHECK_BYTES
}

// The binary columns of `n` contacts, read straight into the storage once
// the stream is known to hold exactly their bytes (so a corrupt count
// allocates nothing); from a pipe, read in pieces up to one byte more than
// they need first.
template <class T, Features F>
ContactArrays<T, F> read_binary_columns(std::istream& in, std::size_t n) {
  std::size_t number_columns = 0, byte_columns = 0;
  ContactArrays<T, F>(1).for_each_column_buffer([&](const T*) { ++number_columns; },
                                                [&](const std::uint8_t*) { ++byte_columns; });
  const std::size_t per_contact = number_columns * sizeof(T) + byte_columns;
  if (n > std::numeric_limits<std::uintmax_t>::max() / per_contact ||
      n > std::size_t(std::numeric_limits<std::streamsize>::max()) / per_contact)
    malformed(2, std::to_string(n) + " contacts: more than any file can hold");
  const std::uintmax_t needed = std::uintmax_t(n) * per_contact;
  std::optional<std::uintmax_t> present = bytes_left(in);
  std::string piped;
  std::istringstream piped_in;
  if (!present) {
    char piece[1 << 16];
    while (piped.size() <= needed && (in.read(piece, sizeof piece), in.gcount() > 0))
      piped.append(piece, std::size_t(in.gcount()));
    present = piped.size();
    piped_in.str(std::move(piped));
  }
  if (*present < needed)
    throw std::invalid_argument("checkpoint: truncated binary columns: " + std::to_string(n) + " contacts need " +
                                std::to_string(needed) + " bytes, the file holds " + std::to_string(*present));
  if (*present > needed)
    throw std::invalid_argument("checkpoint: bytes after the last of its " + std::to_string(n) + " contacts (" +
                                std::to_string(*present - needed) + (*present - needed > (1u << 16) ? "+" : "") +
                                " of them)");
  std::istream& source = piped_in.str().empty() ? in : piped_in;
  ContactArrays<T, F> loaded(n);
  loaded.for_each_column_buffer(
      [&](T* c) {
        if (!source.read(reinterpret_cast<char*>(c), std::streamsize(n * sizeof(T))))
          throw std::invalid_argument("checkpoint: truncated binary columns");
      },
      [&](std::uint8_t* c) {
        if (!source.read(reinterpret_cast<char*>(c), std::streamsize(n)))
          throw std::invalid_argument("checkpoint: truncated binary columns");
      });
  check_byte_columns<T, F>(loaded.view(), n);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (F.bonds) {
      const BondConstants<T, F> b = loaded.bond(i);
      check_loaded_numbers<T, F>(loaded.state(i), &b, "checkpoint contact " + std::to_string(i));
    } else {
      check_loaded_numbers<T, F>(loaded.state(i), nullptr, "checkpoint contact " + std::to_string(i));
    }
  }
  return loaded;
}

}  // namespace detail

// One contact from the fields write_text_contact writes: `line` from
// "contact" to its end. Every field is read whole and checked as a loaded
// checkpoint's (finite numbers, bond constants not negative, kinds and flags
// in range); a bad field throws std::invalid_argument "WHERE: field NAME:
// ...", `where` naming the line ("checkpoint line 3").
template <class T, Features F>
void read_text_contact(std::string_view line, const std::string& where, ContactState<T, F>& s,
                       BondConstants<T, F>& b) {
  const char* p = line.data();
  const char* end = line.data() + line.size();
  const auto fail = [&](const std::string& what) { throw std::invalid_argument(where + ": " + what); };
  const auto word = [&]() -> std::string_view {
    while (p < end && *p == ' ') ++p;
    const char* start = p;
    while (p < end && *p != ' ') ++p;
    return {start, std::size_t(p - start)};
  };
  if (word() != "contact") fail("expected 'contact'");
  const auto number = [&](const char* name, auto& v) {
    const std::string_view w = word();
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (w.empty() || r.ec != std::errc() || r.ptr != w.data() + w.size())
      fail(std::string("field ") + name + ": expected a number, got '" + std::string(w) + "'");
  };
  const auto small = [&](const char* name, int limit) {
    int v = -1;
    number(name, v);
    if (v < 0 || v > limit)
      fail(std::string("field ") + name + " = " + std::to_string(v) + " is out of range [0, " + std::to_string(limit) +
           "]");
    return v;
  };
  const auto read_field = [&](const char* name, auto& v) {
    using V = std::remove_cvref_t<decltype(v)>;
    if constexpr (std::is_enum_v<V> || std::is_same_v<V, bool>) v = V(small(name, largest_byte_value<V>()));
    else detail::for_each_number<T>([&](T& x) { number(name, x); }, v);
  };
  s = {};
  b = {};
  for_each_state_field(read_field, s);
  if constexpr (F.bonds) {
    if (word() != "|") fail("expected '|' before the bond constants");
    for_each_bond_field(read_field, b);
  }
  if (!word().empty()) fail("more values than the layout has");
  detail::check_loaded_numbers<T, F>(s, F.bonds ? &b : nullptr, where);
}

namespace detail {

// The text lines of `n` contacts, appended one by one (memory grows with the
// lines present, not with the count the header claims).
template <class T, Features F>
ContactArrays<T, F> read_text_contacts(std::istream& in, std::size_t n) {
  ContactArrays<T, F> loaded;
  loaded.reserve(std::min<std::size_t>(n, 4096));
  std::string line;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t line_number = i + 3;
    if (!std::getline(in, line)) malformed(line_number, "missing, " + std::to_string(n) + " contacts expected");
    ContactState<T, F> s{};
    BondConstants<T, F> b{};
    read_text_contact<T, F>(line, "checkpoint line " + std::to_string(line_number), s, b);
    if constexpr (F.bonds) loaded.push_back(s, b);
    else loaded.push_back(s);
  }
  return loaded;
}

}  // namespace detail

// Replaces `contacts` by the checkpoint's. Throws std::invalid_argument on a
// layout other than this build's (both tags in the message), a malformed or
// truncated file, a count the file does not hold, bytes after the end, a
// non-finite number, a negative bond constant or a byte outside its field's
// values; `contacts` is then left as it was. Nothing is allocated beyond
// what the file holds.
template <class T, Features F>
void load_contacts(std::istream& in, ContactArrays<T, F>& contacts) {
  std::string tag, header;
  if (!std::getline(in, tag)) detail::malformed(1, "empty file, expected the layout tag");
  if (!tag.empty() && tag.back() == '\r')
    detail::malformed(1, "the file has Windows (CRLF) line endings; checkpoints end their lines with LF only "
                         "(convert it back, e.g. with dos2unix, or copy it in binary mode)");
  const std::string expected = layout_tag<T, F>();
  if (tag != expected)
    throw std::invalid_argument("checkpoint: the layout differs from this build's (another number type, feature set "
                                "or version)\n  file:  " + tag + "\n  build: " + expected);
  if (!std::getline(in, header)) detail::malformed(2, "missing, expected 'binary N' or 'text N'");
  const auto space = header.find(' ');
  const std::string kind = header.substr(0, space);
  std::size_t n = 0;
  const char* first = header.data() + (space == std::string::npos ? header.size() : space + 1);
  const char* last = header.data() + header.size();
  const auto counted = std::from_chars(first, last, n);
  if ((kind != "binary" && kind != "text") || space == std::string::npos || counted.ec != std::errc() ||
      counted.ptr != last || first == last)
    detail::malformed(2, "'" + header + "', expected 'binary N' or 'text N'");
  ContactArrays<T, F> loaded;
  try {
    loaded = kind == "binary" ? detail::read_binary_columns<T, F>(in, n) : detail::read_text_contacts<T, F>(in, n);
  } catch (const std::length_error& e) {  // a count no storage can hold
    detail::malformed(2, std::to_string(n) + " contacts: " + e.what());
  } catch (const std::bad_alloc&) {
    detail::malformed(2, std::to_string(n) + " contacts: more than this machine's memory holds");
  }
  if (in.peek() != std::char_traits<char>::eof())
    throw std::invalid_argument("checkpoint: bytes after the last of its " + std::to_string(n) + " contacts");
  contacts = std::move(loaded);
}

}  // namespace bondlaw
