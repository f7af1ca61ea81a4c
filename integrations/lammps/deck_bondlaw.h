// What the decks' own records and input checks go through. Every write is
// checked: a failed one (a full disk) stops the run with an error naming the
// file, where LAMMPS's fix print, print ... file and dump write on silently.
//
// fix ID group bondlaw/record N FILE LINE [title TITLE] [continue yes|no]
//   As fix print N LINE file FILE: every N steps, and at a run's setup on a
//   multiple of N, LINE with its variables substituted ($(...), ${...}) is
//   a row of FILE, written by rank 0 and flushed. A row starts with its step;
//   each step is written once (the next run's setup skips the step the run
//   before ended on). TITLE, when given, is the file's first line.
//   continue yes: an existing FILE is continued at the present step, as
//   bond_style bondlaw continues its events file: its rows up to this step
//   are kept, those of later steps (an earlier, longer run wrote them, of
//   which this one is a continuation) dropped, and the log says how many.
//   A file that is not this record (its first line not TITLE, a line that
//   does not start with a step, steps out of order) is refused, left as it is.
// fix ID group bondlaw/dump N FILE local c_ID | atoms
//   LAMMPS's text dumps (OVITO reads them) every N steps, and at a run's
//   setup on a multiple of N, into FILE with its * replaced by the step:
//   local: the rows of the local compute ID, as dump local ... c_ID[*]
//   (ITEM: ENTRIES c_ID[1] ...), sorted; atoms: the group's spheres, as
//   dump custom ... id type radius x y z vx vy vz, sorted by id. The same
//   files on any number of ranks; numbers %.17g.
// bondlaw/write FILE TEXT
//   As print TEXT file FILE: TEXT with its variables substituted becomes FILE.
// bondlaw/check NAME VALUE RANGE [WHAT ...]
//   Stops unless VALUE (the deck's variable NAME) is a finite number in RANGE,
//   written as (a,b), [a,b], [a,b) or (a,b] (inf allowed), or one of the
//   words of {a,b,...}; the error names NAME, VALUE, RANGE and WHAT.
#pragma once

#include "cement_bondlaw.h"  // LAMMPS's Command base (Debian installs no command.h)
#include "fix.h"

#include <cstdio>
#include <string>

namespace LAMMPS_NS {

// Input::substitute (as fix print and print call it) on LAMMPS-allocated
// buffers, which it may grow. Call it on every rank: a variable may invoke
// a compute, which may be collective.
class DeckSubstitution {
 public:
  explicit DeckSubstitution(LAMMPS *lmp) : lmp_(lmp) {}
  DeckSubstitution(const DeckSubstitution &) = delete;
  DeckSubstitution &operator=(const DeckSubstitution &) = delete;
  ~DeckSubstitution();
  std::string operator()(const std::string &text);

 private:
  LAMMPS *lmp_;
  char *copy_ = nullptr, *work_ = nullptr;
  int max_copy_ = 0, max_work_ = 0;
};

class FixBondlawRecord : public Fix {
 public:
  FixBondlawRecord(LAMMPS *lmp, int narg, char **arg);
  ~FixBondlawRecord() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;

 private:
  void create();
  void continue_file();
  void write(const std::string &text);
  std::string name() const;
  std::string file_, line_, title_;
  FILE *fp_ = nullptr;     // rank 0 only
  bigint last_step_ = -1;  // the last step with a row in the file (every rank knows it)
  DeckSubstitution substitute_;
};

class FixBondlawDump : public Fix {
 public:
  FixBondlawDump(LAMMPS *lmp, int narg, char **arg);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;

 private:
  std::string file_, compute_id_;  // compute_id_ empty: the atoms
  int compute_ = -1;
  bigint last_step_ = -1;
};

class WriteBondlaw : public Command {
 public:
  explicit WriteBondlaw(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
};

class CheckBondlaw : public Command {
 public:
  explicit CheckBondlaw(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
};

}  // namespace LAMMPS_NS
