// Checkpoints (checkpoint.hpp): the layout tag names what the layout depends
// on, save and load round-trip bit for bit in both formats, and a mismatched,
// malformed, truncated or unwritable checkpoint is an error.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <cstdlib>
#include <new>
#include <random>
#include <sstream>
#include <streambuf>

#include "contact_rig.hpp"  // R0

// The largest single allocation since reset: a corrupt count must not allocate what the file does not hold.
namespace {
std::size_t largest_allocation = 0;
void* counted(std::size_t n, std::size_t alignment) {
  if (n > largest_allocation) largest_allocation = n;
  const std::size_t a = alignment < alignof(std::max_align_t) ? alignof(std::max_align_t) : alignment;
  void* p = std::aligned_alloc(a, (n + a - 1) / a * a + (n == 0 ? a : 0));
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace
void* operator new(std::size_t n) { return counted(n, alignof(std::max_align_t)); }
void* operator new[](std::size_t n) { return counted(n, alignof(std::max_align_t)); }
void* operator new(std::size_t n, std::align_val_t a) { return counted(n, std::size_t(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted(n, std::size_t(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using bondlaw::CheckpointFormat;
using bondlaw::ContactArrays;

namespace {

// Contacts with history: bonds formed and stepped (some broken, some sliding), a few extreme numbers.
template <class T, bondlaw::Features F>
ContactArrays<T, F> stepped_contacts(std::size_t n) {
  ContactArrays<T, F> a;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const bondlaw::ContactLaw<T, F> law;
  for (std::size_t i = 0; i < n; ++i) {
    bondlaw::ContactKinematics<T> k{};
    k.normal = {0, 0, 1};
    k.radius1 = k.radius2 = rig::R0<T>;
    k.dt = T(1e-7);
    k.overlap = T(1e-7);
    typename bondlaw::ContactLaw<T, F>::State s{};
    [[maybe_unused]] typename bondlaw::ContactLaw<T, F>::Bond bond{};
    if constexpr (F.bonds) {
      const T Hb = i % 2 ? T(3e-6) : T(0);
      bond = law.make_bond(rig::R0<T>, rig::R0<T>, T(0.29) * T(2) * rig::R0<T>, Hb);
      k.overlap = -Hb;
      s = law.form_bond(s, bond, k.overlap);
    }
    for (int step = 0; step < 40; ++step) {
      k.overlap += T(2e-9 * u(rng));
      k.contact_velocity = {T(0.3 * u(rng)), T(0.3 * u(rng)), T(0)};
      k.relative_angular_velocity = {T(1e3 * u(rng)), T(0), T(1e3 * u(rng))};
      if constexpr (F.bonds) s = law.step(s, bond, k).state;
      else s = law.step(s, k).state;
    }
    if constexpr (F.bonds) a.push_back(s, bond);
    else a.push_back(s);
  }
  auto s = a.state(0);
  s.shear_force.x = std::numeric_limits<T>::denorm_min();
  s.shear_force.y = -std::numeric_limits<T>::max();
  s.shear_force.z = T(1) / T(3);
  a.set_state(0, s);
  return a;
}

template <class T, bondlaw::Features F>
bool same_contacts(const ContactArrays<T, F>& a, const ContactArrays<T, F>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a.state(i) == b.state(i))) return false;
    if constexpr (F.bonds)
      if (!(a.bond(i) == b.bond(i))) return false;
  }
  return true;
}

template <class T, bondlaw::Features F>
void round_trip() {
  const auto contacts = stepped_contacts<T, F>(50);
  for (const auto format : {CheckpointFormat::binary, CheckpointFormat::text}) {
    std::stringstream file;
    bondlaw::save_contacts(file, contacts, format);
    ContactArrays<T, F> back(7);
    bondlaw::load_contacts(file, back);
    INFO("format ", int(format));
    CHECK(same_contacts(contacts, back));
  }
}

}  // namespace

TEST_CASE("the layout tag names the number type, byte order, features and every field") {
  const std::string tag = bondlaw::layout_tag<double>();
  CHECK(tag.find("scalar double 8") != std::string::npos);
  CHECK(tag.find("features rolling twisting bonds serial modification1 modification2 diagnostics;") != std::string::npos);
  CHECK(tag.find("shear_force:v3") != std::string::npos);
  CHECK(tag.find("slip_displacement:v3") != std::string::npos);
  CHECK(tag.find("bond:kind") != std::string::npos);
  CHECK(tag.find("strength:s4") != std::string::npos);
  CHECK(tag.find("breakable:bool") != std::string::npos);
  // Each of these changes the layout, and the tag.
  CHECK(bondlaw::layout_tag<float>() != tag);
  CHECK(bondlaw::layout_tag<double, bondlaw::full_model_with_energy>() != tag);
  CHECK(bondlaw::layout_tag<double, bondlaw::unbonded_only>().find("; bond none") != std::string::npos);
  CHECK(bondlaw::layout_tag<double, bondlaw::minimal_bonded>() != tag);
  CHECK(bondlaw::feature_names(bondlaw::Features{.rolling = false, .twisting = false, .bonds = false, .serial = false,
                                                 .modification1 = false, .modification2 = false,
                                                 .diagnostics = false}) == "none");
}

TEST_CASE_TEMPLATE("save and load round-trip bit for bit, binary and text", T, float, double) {
  round_trip<T, bondlaw::full_model>();
  round_trip<T, bondlaw::full_model_with_energy>();
  round_trip<T, bondlaw::unbonded_only>();
  round_trip<T, bondlaw::minimal_bonded>();
}

TEST_CASE("a checkpoint of another layout is refused, naming both") {
  const auto contacts = stepped_contacts<double, bondlaw::full_model>(3);
  std::stringstream file;
  bondlaw::save_contacts(file, contacts);
  ContactArrays<double, bondlaw::full_model_with_energy> other;
  CHECK_THROWS_WITH_AS(bondlaw::load_contacts(file, other), doctest::Contains("the layout differs from this build's"),
                       std::invalid_argument);
  std::stringstream again;
  bondlaw::save_contacts(again, contacts);
  ContactArrays<float, bondlaw::full_model> as_float;
  try {
    bondlaw::load_contacts(again, as_float);
    FAIL("loaded a double checkpoint as float");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("file:  bondlaw-contacts 1; scalar double") != std::string::npos);
    CHECK(what.find("build: bondlaw-contacts 1; scalar float") != std::string::npos);
  }
}

TEST_CASE("malformed, truncated and over-long checkpoints are errors; the storage is left as it was") {
  const auto contacts = stepped_contacts<double, bondlaw::full_model>(4);
  std::stringstream text_file, binary_file;
  bondlaw::save_contacts(text_file, contacts, CheckpointFormat::text);
  bondlaw::save_contacts(binary_file, contacts, CheckpointFormat::binary);
  const std::string text = text_file.str(), binary = binary_file.str();
  const auto load = [&](const std::string& content) {
    std::istringstream in(content);
    ContactArrays<double> target = contacts;
    try {
      bondlaw::load_contacts(in, target);
    } catch (...) {
      CHECK(same_contacts(target, contacts));  // untouched
      throw;
    }
  };
  const std::string tag = bondlaw::layout_tag<double>() + "\n";
  CHECK_THROWS_WITH_AS(load(""), doctest::Contains("empty file"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(load(tag), doctest::Contains("line 2"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(load(tag + "text 4x\n"), doctest::Contains("expected 'binary N' or 'text N'"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(load(tag + "zip 4\n"), doctest::Contains("expected 'binary N'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(load(binary.substr(0, binary.size() - 1)), doctest::Contains("truncated"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(load(binary + "x"), doctest::Contains("bytes after"), std::invalid_argument);
  // The byte columns end the file, 4 bytes each: the states' bond kinds, the constants' kinds, the breakable
  // flags. Contact 3's byte of one of them set to 7 (a flag byte 7 would read as true).
  for (const auto& [from_end, message] : {std::pair{1, "contact 3: field breakable = 7 is out of range [0, 1]"},
                                          std::pair{5, "contact 3: field kind = 7 is out of range [0, 2]"},
                                          std::pair{9, "contact 3: field bond = 7 is out of range [0, 2]"}}) {
    std::string bad_byte = binary;
    bad_byte[bad_byte.size() - std::size_t(from_end)] = char(7);
    CHECK_THROWS_WITH_AS(load(bad_byte), doctest::Contains(message), std::invalid_argument);
  }
  CHECK_THROWS_WITH_AS(load(text.substr(0, text.rfind('\n', text.size() - 2) + 1)),
                       doctest::Contains("4 contacts expected"), std::invalid_argument);
  const std::size_t first_contact = text.find("\ncontact ") + 1;
  std::string bad = text;
  bad.replace(bad.find(" ", first_contact), 1, " 1e-4abc ");
  CHECK_THROWS_WITH_AS(load(bad), doctest::Contains("field shear_force: expected a number, got '1e-4abc'"),
                       std::invalid_argument);
  std::string extra = text;
  extra.insert(extra.find('\n', first_contact), " 7");
  CHECK_THROWS_WITH_AS(load(extra), doctest::Contains("more values than the layout has"), std::invalid_argument);
  std::string kind = text;
  const auto bar = kind.find(" |", first_contact);
  kind.replace(kind.rfind(' ', bar - 1), bar - kind.rfind(' ', bar - 1), " 7");  // the state's bond kind
  CHECK_THROWS_WITH_AS(load(kind), doctest::Contains("field bond = 7 is out of range [0, 2]"), std::invalid_argument);
}

TEST_CASE("a full disk is an error, never a short checkpoint") {
  const auto contacts = stepped_contacts<double, bondlaw::full_model>(200);
  for (const auto format : {CheckpointFormat::binary, CheckpointFormat::text}) {
    std::ofstream full("/dev/full", std::ios::binary);
    REQUIRE(full.is_open());
    CHECK_THROWS_WITH_AS(bondlaw::save_contacts(full, contacts, format), doctest::Contains("failed (disk full?)"),
                         std::runtime_error);
  }
}

namespace {

// A stream that cannot seek (a pipe): the loader reads it in pieces.
class PipeBuffer : public std::streambuf {
 public:
  explicit PipeBuffer(std::string data) : data_(std::move(data)) { setg(data_.data(), data_.data(), data_.data() + data_.size()); }

 private:
  std::string data_;
};

// The checkpoint's header with another count.
std::string with_count(const std::string& file, const std::string& count) {
  const std::size_t line2 = file.find('\n') + 1, space = file.find(' ', line2), end = file.find('\n', line2);
  return file.substr(0, space + 1) + count + file.substr(end);
}

}  // namespace

TEST_CASE("storage too large to size is a std::length_error, never a wrapped size") {
  CHECK_THROWS_AS(ContactArrays<double>(~std::size_t(0)), std::length_error);
  CHECK_THROWS_AS(ContactArrays<float>(~std::size_t(0) / 2), std::length_error);
  CHECK_THROWS_AS(ContactArrays<double>(~std::size_t(0) / 8 - 1), std::length_error);
  ContactArrays<double> a(3);
  CHECK_THROWS_AS(a.resize(~std::size_t(0)), std::length_error);
  CHECK(a.size() == 3);  // left as it was
}

TEST_CASE_TEMPLATE("a corrupt count is refused before anything is allocated for it", T, float, double) {
  const auto contacts = stepped_contacts<T, bondlaw::full_model>(4);
  for (const auto format : {CheckpointFormat::binary, CheckpointFormat::text}) {
    std::stringstream file;
    bondlaw::save_contacts(file, contacts, format);
    const std::string saved = file.str();
    INFO("format ", int(format));
    for (const char* count : {"18446744073709551615", "9223372036854775807", "1000000000000", "5000000"}) {
      INFO("count ", count);
      for (const bool piped : {false, true}) {
        ContactArrays<T, bondlaw::full_model> target;
        largest_allocation = 0;
        PipeBuffer pipe(with_count(saved, count));
        std::istream pipe_in(&pipe);
        std::istringstream file_in(with_count(saved, count));
        CHECK_THROWS_AS(bondlaw::load_contacts(piped ? pipe_in : file_in, target), std::invalid_argument);
        CHECK(largest_allocation < (std::size_t(1) << 20));  // the file is ~1 KB; 5e6 contacts would be ~1 GB
      }
    }
    // Through a pipe the checkpoint still loads, bit for bit.
    PipeBuffer pipe(saved);
    std::istream pipe_in(&pipe);
    ContactArrays<T, bondlaw::full_model> back;
    bondlaw::load_contacts(pipe_in, back);
    CHECK(same_contacts(contacts, back));
    PipeBuffer short_pipe(saved.substr(0, saved.size() - 2));
    std::istream short_in(&short_pipe);
    CHECK_THROWS_AS(bondlaw::load_contacts(short_in, back), std::invalid_argument);
    // Fewer contacts than the file holds (a binary file read through a pipe stops one byte past them).
    for (const char* count : {"1", "0"}) {
      largest_allocation = 0;
      PipeBuffer long_pipe(with_count(saved, count));
      std::istream long_in(&long_pipe);
      CHECK_THROWS_AS(bondlaw::load_contacts(long_in, back), std::invalid_argument);
      CHECK(largest_allocation < (std::size_t(1) << 20));
    }
  }
}

TEST_CASE_TEMPLATE("a checkpoint holding non-finite numbers or negative bond constants is refused, naming the field",
                   T, float, double) {
  const auto contacts = stepped_contacts<T, bondlaw::full_model>(2);
  std::stringstream text_file, binary_file;
  bondlaw::save_contacts(text_file, contacts, CheckpointFormat::text);
  bondlaw::save_contacts(binary_file, contacts, CheckpointFormat::binary);
  const std::string text = text_file.str();
  const auto load = [](const std::string& content) {
    std::istringstream in(content);
    ContactArrays<T, bondlaw::full_model> target;
    bondlaw::load_contacts(in, target);
  };
  // Line 4 (the second contact): its first bond constant, normal_stiffness, then the first of strength (Rnc).
  const std::size_t line4 = text.find("\ncontact ", text.find("\ncontact ") + 1) + 1;
  const std::size_t bar = text.find(" | ", line4) + 3;
  const std::size_t after_stiffness = text.find(' ', bar);
  const std::size_t strength = text.find(' ', text.find(' ', text.find(' ', after_stiffness + 1) + 1) + 1) + 1;
  const auto replaced = [&](std::size_t at, const std::string& value) {
    return text.substr(0, at) + value + text.substr(text.find(' ', at));
  };
  CHECK_THROWS_WITH_AS(load(replaced(bar, "nan")),
                       doctest::Contains("line 4: field normal_stiffness = nan is out of range [0, inf), finite"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(load(replaced(strength, "-1e30")),
                       doctest::Contains("line 4: field strength = -1e+30 is out of range [0, inf), finite"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(load(replaced(text.find(' ', line4) + 1, "inf")),
                       doctest::Contains("line 4: field shear_force = inf is out of range (-inf, inf), finite"),
                       std::invalid_argument);
  // Binary: the first column is the states' shear_force.x; contact 1's made NaN.
  std::string binary = binary_file.str();
  const std::size_t columns = binary.find('\n', binary.find('\n') + 1) + 1;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  std::memcpy(&binary[columns + sizeof(T)], &nan, sizeof(T));
  CHECK_THROWS_WITH_AS(load(binary), doctest::Contains("contact 1: field shear_force = nan"), std::invalid_argument);
}

TEST_CASE("a checkpoint with Windows line endings is named as such") {
  const auto contacts = stepped_contacts<double, bondlaw::full_model>(2);
  std::stringstream file;
  bondlaw::save_contacts(file, contacts, CheckpointFormat::text);
  std::string crlf;
  for (const char c : file.str()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::istringstream in(crlf);
  ContactArrays<double> target;
  CHECK_THROWS_WITH_AS(bondlaw::load_contacts(in, target), doctest::Contains("Windows (CRLF) line endings"),
                       std::invalid_argument);
}
