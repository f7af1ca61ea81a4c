// fix bondlaw/record, fix bondlaw/dump, bondlaw/write and bondlaw/check
// (deck_bondlaw.h): the decks' records, each write checked, and their input checks.
#include <mpi.h>

#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

#include "deck_bondlaw.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "lammps.h"
#include "lammps_input.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace bondlaw_lammps;

namespace {

// The step a row starts with (its first token, an integer), or false.
bool row_step(const std::string &line, long long &step) {
  const char *begin = line.data(), *end = begin + line.size();
  const auto [last, ec] = std::from_chars(begin, end, step);
  return ec == std::errc{} && last != begin && (last == end || *last == ' ' || *last == '\t');
}

// The next multiple of `every` from `step` on (`step` itself when it is one).
bigint next_multiple(bigint step, int every) { return (step + every - 1) / every * every; }

std::string trimmed(const std::string &s) {
  const auto first = s.find_first_not_of(" \t"), last = s.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

// Rank 0: `text` written and flushed, or the run stops naming `file`.
void write_checked(Error *error, FILE *fp, const std::string &text, const std::string &who, const std::string &file) {
  if (std::fwrite(text.data(), 1, text.size(), fp) != text.size() || std::fflush(fp) != 0 || std::ferror(fp))
    fail_one(error, who + ": cannot write " + file + ": " + std::strerror(errno));
}

}  // namespace

// ---- substitution of variables, as fix print ----

DeckSubstitution::~DeckSubstitution() {
  lmp_->memory->sfree(copy_);
  lmp_->memory->sfree(work_);
}

std::string DeckSubstitution::operator()(const std::string &text) {
  const int size = int(text.size()) + 1;
  if (max_copy_ < size) {
    copy_ = static_cast<char *>(lmp_->memory->srealloc(copy_, size, "bondlaw:copy"));
    max_copy_ = size;
  }
  if (max_work_ < size) {
    work_ = static_cast<char *>(lmp_->memory->srealloc(work_, size, "bondlaw:work"));
    max_work_ = size;
  }
  std::memcpy(copy_, text.c_str(), std::size_t(size));
  lmp_->input->substitute(copy_, work_, max_copy_, max_work_, 0);
  return copy_;
}

// ---- fix bondlaw/record ----

FixBondlawRecord::FixBondlawRecord(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), substitute_(lmp) {
  if (narg < 6) fail_all(error, name() + ": expected N FILE LINE [title TITLE] [continue yes|no]");
  nevery = int(integer(error, name(), "N", arg[3], 1, 1000000000));
  time_depend = 1;  // its rows are kept in step order: LAMMPS then refuses a reset_timestep while it is defined
  file_ = arg[4];
  line_ = arg[5];
  bool continued = false;
  for (int i = 6; i < narg; i += 2) {
    const std::string key = arg[i];
    if (key != "title" && key != "continue")
      fail_all(error, name() + ": unknown keyword '" + key + "'; expected title, continue");
    if (i + 1 >= narg) fail_all(error, name() + ": " + key + " needs a value");
    const std::string value = arg[i + 1];
    if (key == "title") {
      title_ = value;
    } else if (value == "yes" || value == "no") {
      continued = value == "yes";
    } else {
      fail_all(error, name() + ": continue expects yes or no, got '" + value + "'");
    }
  }
  if (comm->me == 0) continued ? continue_file() : create();
  MPI_Bcast(&last_step_, 1, MPI_LMP_BIGINT, 0, world);
}

// Every row is flushed and checked when written: nothing is left for fclose to write.
FixBondlawRecord::~FixBondlawRecord() {
  if (fp_) std::fclose(fp_);
}

std::string FixBondlawRecord::name() const { return "fix " + std::string(id) + " bondlaw/record"; }

int FixBondlawRecord::setmask() { return END_OF_STEP; }

// Rank 0: a new file, its title the first line.
void FixBondlawRecord::create() {
  fp_ = std::fopen(file_.c_str(), "w");
  if (!fp_) fail_one(error, name() + ": cannot create " + file_ + ": " + std::strerror(errno));
  if (!title_.empty()) write(title_ + "\n");
}

// Rank 0. The rows up to the present step kept, later ones dropped, as the
// bond style continues its events file: a continuation from a restart file
// into the directory of the run it continues writes each step once.
void FixBondlawRecord::continue_file() {
  namespace fs = std::filesystem;
  const bigint now = update->ntimestep;
  std::error_code ec;
  if (!fs::is_regular_file(file_, ec) || fs::file_size(file_, ec) == 0) {
    create();
    utils::logmesg(lmp, name() + ": " + file_ + " new at step " + std::to_string(now) + "\n");
    return;
  }
  std::ifstream in(file_, std::ios::binary);
  if (!in) fail_one(error, name() + ": " + file_ + " exists but cannot be read");
  const auto refuse = [&](const std::string &why) {
    fail_one(error, name() + ": " + file_ + " is not its record (" + why + "): remove it or name another file");
  };
  std::string line;
  std::uintmax_t read = 0, keep = 0;  // bytes read, bytes kept
  if (!title_.empty()) {
    if (!std::getline(in, line) || line != title_) refuse("its first line is not '" + title_ + "'");
    if (in.eof()) {  // the title alone, cut short: written again
      in.close();
      create();
      return;
    }
    read = keep = line.size() + 1;
  }
  long number_of_line = title_.empty() ? 0 : 1, kept = 0, dropped = 0;
  long long last = -1;
  bool later = false;
  while (std::getline(in, line)) {
    ++number_of_line;
    const bool complete = !in.eof();  // the last row of a run cut short may lack its newline
    read += line.size() + (complete ? 1 : 0);
    long long step = 0;
    if (!row_step(line, step))
      refuse("line " + std::to_string(number_of_line) + " does not start with a step: '" + line + "'");
    if (step <= last)
      refuse("line " + std::to_string(number_of_line) + ": step " + std::to_string(step) + " after step " +
             std::to_string(last));
    last = step;
    if (complete && step <= now && !later) {
      ++kept;
      keep = read;
      last_step_ = step;
    } else {
      later = true;
      ++dropped;
    }
  }
  if (in.bad()) fail_one(error, name() + ": error reading " + file_);
  in.close();
  fs::resize_file(file_, keep, ec);
  if (ec)
    fail_one(error, name() + ": cannot truncate " + file_ + " to the rows up to step " + std::to_string(now) + ": " +
                        ec.message());
  fp_ = std::fopen(file_.c_str(), "a");
  if (!fp_) fail_one(error, name() + ": cannot append to " + file_ + ": " + std::strerror(errno));
  utils::logmesg(lmp, name() + ": " + file_ + " continued at step " + std::to_string(now) + ": " +
                          std::to_string(kept) + " earlier rows kept, " + std::to_string(dropped) +
                          " of later steps dropped\n");
}

void FixBondlawRecord::write(const std::string &text) { write_checked(error, fp_, text, name(), file_); }

// As fix print: the computes the row's variables invoke are told its next step.
void FixBondlawRecord::init() { modify->addstep_compute_all(next_multiple(update->ntimestep, nevery)); }

void FixBondlawRecord::setup(int) {
  if (update->ntimestep % nevery == 0) end_of_step();
}

void FixBondlawRecord::end_of_step() {
  const bigint step = update->ntimestep;
  if (step <= last_step_) return;  // the row of the step the last run ended on, or one kept from a longer run
  modify->clearstep_compute();
  const std::string row = substitute_(line_);
  modify->addstep_compute(step + nevery);
  last_step_ = step;
  if (comm->me == 0) write(row + "\n");
}

// ---- fix bondlaw/dump ----

FixBondlawDump::FixBondlawDump(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  const std::string where = "fix " + std::string(id) + " bondlaw/dump";
  if (narg < 6) fail_all(error, where + ": expected N FILE local c_ID | atoms");
  nevery = int(integer(error, where, "N", arg[3], 1, 1000000000));
  file_ = arg[4];
  if (std::count(file_.begin(), file_.end(), '*') != 1)
    fail_all(error, where + ": FILE " + file_ + " needs one * (the step: a file per dump)");
  const std::string what = arg[5];
  if (what == "local" && narg == 7 && std::strncmp(arg[6], "c_", 2) == 0 && arg[6][2] != '\0') {
    compute_id_ = arg[6] + 2;
  } else if (what != "atoms" || narg != 6) {
    fail_all(error, where + ": expected 'local c_ID' or 'atoms' after FILE");
  }
}

int FixBondlawDump::setmask() { return END_OF_STEP; }

void FixBondlawDump::init() {
  const std::string where = "fix " + std::string(id) + " bondlaw/dump";
  if (domain->triclinic) fail_all(error, where + ": triclinic boxes are not written");
  if (compute_id_.empty()) {
    if (!atom->radius_flag) fail_all(error, where + " atoms needs atom radii (atom_style sphere)");
    return;
  }
  compute_ = modify->find_compute(compute_id_);
  if (compute_ < 0) fail_all(error, where + ": no compute " + compute_id_);
  if (!modify->compute[compute_]->local_flag)
    fail_all(error, where + ": compute " + compute_id_ + " computes no local data");
  modify->addstep_compute_all(next_multiple(update->ntimestep, nevery));
}

void FixBondlawDump::setup(int) {
  if (update->ntimestep % nevery == 0) end_of_step();
}

// Every rank's rows gathered to rank 0, sorted, written there.
void FixBondlawDump::end_of_step() {
  const bigint step = update->ntimestep;
  if (step == last_step_) return;  // the step the last run ended on
  last_step_ = step;
  int columns = 9;  // atoms: id type radius x y z vx vy vz
  std::vector<double> mine;
  if (compute_id_.empty()) {
    for (int i = 0; i < atom->nlocal; ++i) {
      if (!(atom->mask[i] & groupbit)) continue;
      const double row[9] = {double(atom->tag[i]), double(atom->type[i]), atom->radius[i],
                             atom->x[i][0],        atom->x[i][1],         atom->x[i][2],
                             atom->v[i][0],        atom->v[i][1],         atom->v[i][2]};
      mine.insert(mine.end(), row, row + 9);
    }
  } else {
    Compute *compute = modify->compute[compute_];
    modify->clearstep_compute();
    if (!(compute->invoked_flag & Compute::INVOKED_LOCAL)) {
      compute->compute_local();
      compute->invoked_flag |= Compute::INVOKED_LOCAL;
    }
    modify->addstep_compute(step + nevery);
    columns = std::max(1, compute->size_local_cols);
    for (int r = 0; r < compute->size_local_rows; ++r)
      for (int c = 0; c < columns; ++c)
        mine.push_back(compute->size_local_cols == 0 ? compute->vector_local[r] : compute->array_local[r][c]);
  }
  const int count = int(mine.size());
  std::vector<int> counts(std::size_t(comm->nprocs)), offsets(std::size_t(comm->nprocs));
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (comm->me == 0) {
    std::exclusive_scan(counts.begin(), counts.end(), offsets.begin(), 0);
    all.resize(std::size_t(offsets.back() + counts.back()));
  }
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, world);
  if (comm->me != 0) return;

  const std::size_t rows = all.size() / std::size_t(columns), width = std::size_t(columns);
  std::vector<std::size_t> order(rows);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(&all[a * width], &all[(a + 1) * width], &all[b * width],
                                        &all[(b + 1) * width]);
  });
  std::string file = file_;
  file.replace(file.find('*'), 1, std::to_string(step));
  const std::string who = "fix " + std::string(id) + " bondlaw/dump";
  FILE *fp = std::fopen(file.c_str(), "w");
  if (!fp) fail_one(error, who + ": cannot create " + file + ": " + std::strerror(errno));
  char bounds[16];
  domain->boundary_string(bounds);
  const bool atoms = compute_id_.empty();
  bool ok = std::fprintf(fp, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF %s\n%zu\nITEM: BOX BOUNDS %s\n",
                         static_cast<long long>(step), atoms ? "ATOMS" : "ENTRIES", rows, bounds) > 0;
  for (int a = 0; a < 3; ++a) ok = ok && std::fprintf(fp, "%.16e %.16e\n", domain->boxlo[a], domain->boxhi[a]) > 0;
  if (atoms) {
    ok = ok && std::fputs("ITEM: ATOMS id type radius x y z vx vy vz\n", fp) >= 0;
  } else {
    std::string names = "ITEM: ENTRIES";
    for (int c = 1; c <= columns; ++c)
      names += " c_" + compute_id_ + (modify->compute[compute_]->size_local_cols ? "[" + std::to_string(c) + "]" : "");
    ok = ok && std::fputs((names + "\n").c_str(), fp) >= 0;
  }
  for (const std::size_t r : order) {
    const double *row = &all[r * width];
    for (std::size_t c = 0; c < width && ok; ++c) {
      const char *separator = c + 1 == width ? "\n" : " ";
      ok = atoms && c < 2 ? std::fprintf(fp, "%lld%s", static_cast<long long>(row[c]), separator) > 0
                          : std::fprintf(fp, "%.17g%s", row[c], separator) > 0;
    }
  }
  ok = ok && std::fflush(fp) == 0 && !std::ferror(fp);
  const int saved_errno = errno;
  if (std::fclose(fp) != 0 || !ok)
    fail_one(error, who + ": cannot write " + file + ": " + std::strerror(ok ? errno : saved_errno));
}

// ---- bondlaw/write FILE TEXT ----

void WriteBondlaw::command(int narg, char **arg) {
  if (narg != 2) fail_all(error, "bondlaw/write: expected FILE TEXT (the text quoted)");
  const std::string file = arg[0], text = DeckSubstitution(lmp)(arg[1]);
  if (comm->me != 0) return;
  FILE *fp = std::fopen(file.c_str(), "w");
  if (!fp) fail_one(error, "bondlaw/write: cannot create " + file + ": " + std::strerror(errno));
  write_checked(error, fp, text + "\n", "bondlaw/write", file);
  if (std::fclose(fp) != 0) fail_one(error, "bondlaw/write: cannot write " + file + ": " + std::strerror(errno));
}

// ---- bondlaw/check NAME VALUE RANGE [WHAT ...] ----

void CheckBondlaw::command(int narg, char **arg) {
  if (narg < 3) fail_all(error, "bondlaw/check: expected NAME VALUE RANGE [WHAT ...]");
  const std::string name = arg[0], value = arg[1], range = arg[2];
  std::string what;
  for (int i = 3; i < narg; ++i) what += std::string(" ") + arg[i];
  const auto malformed = [&] {
    fail_all(error, "bondlaw/check: range '" + range + "' of " + name + " is none of (a,b) [a,b] [a,b) (a,b] {a,b,...}");
  };
  if (range.size() < 3) malformed();
  const std::string inside = range.substr(1, range.size() - 2);
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const auto comma = inside.find(',', from);
    parts.push_back(trimmed(inside.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  std::string shown(1, range.front());  // the range as the error shows it: "(0, 90)"
  for (std::size_t k = 0; k < parts.size(); ++k) shown += (k ? ", " : "") + parts[k];
  shown += range.back();

  if (range.front() == '{') {
    if (range.back() != '}') malformed();
    if (std::find(parts.begin(), parts.end(), value) == parts.end())
      fail_all(error, "variable " + name + " = '" + value + "' is not one of " + shown + what);
    return;
  }
  double low = 0, high = 0, v = 0;
  if ((range.front() != '(' && range.front() != '[') || (range.back() != ')' && range.back() != ']') ||
      parts.size() != 2 || !parse_number(parts[0], low, false) || !parse_number(parts[1], high, false))
    malformed();
  if (!parse_number(value, v, true))
    fail_all(error, "variable " + name + " expects a number, got '" + value + "'; valid range: " + shown + what);
  const bool above = range.front() == '(' ? v > low : v >= low, below = range.back() == ')' ? v < high : v <= high;
  if (!above || !below)
    fail_all(error, "variable " + name + " = " + value + " is out of range; valid range: " + shown + what);
}
