/* ----------------------------------------------------------------------
   The rule of compute dislocation/core (lammps_plugin/dislocation_core_rule.h)
   on the frames of a LAMMPS text dump, without LAMMPS: for each frame one
   line "timestep y_int x width ndefects ncore nclusters" (%.17g; x from the
   box's x origin like analysis.measures.core.Core.x, NaN without defects), which
   tests/python/plugin/test_core_rule.py compares with analysis/measures/core.py.

   usage: core_rule_check DUMP BULK-TYPE BOTTOM-TYPE TOP-TYPE [band B] [gap G] [ideal Z]

   The dump needs the columns type, x, y and c_coord (the contact number).
   band and gap default to the compute's defaults, from a = L / (atoms of
   BOTTOM-TYPE). Exit status 1 with a message on a bad argument or frame.
------------------------------------------------------------------------- */

#include "dislocation_core_rule.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace {

struct Options {
  int bulk, bottom, top;
  double band = -1.0, gap = -1.0;    // < 0: the compute's default
  int ideal = 6;
};

double to_double(const std::string &s)
{
  char *end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw std::runtime_error("not a number: '" + s + "'");
  return v;
}

long to_long(const std::string &s)
{
  char *end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') throw std::runtime_error("not an integer: '" + s + "'");
  return v;
}

std::string next_line(std::istream &in, const char *what)
{
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(std::string("dump ends before ") + what);
  return line;
}

void expect_item(const std::string &line, const std::string &item)
{
  if (line.compare(0, item.size(), item) != 0)
    throw std::runtime_error("expected '" + item + "', got '" + line + "'");
}

// one frame from its "ITEM: TIMESTEP" line (already read) on
void check_frame(std::istream &in, const Options &opt)
{
  const long timestep = to_long(next_line(in, "the timestep"));
  expect_item(next_line(in, "the atom count"), "ITEM: NUMBER OF ATOMS");
  const int natoms = (int) to_long(next_line(in, "the atom count"));
  expect_item(next_line(in, "the box"), "ITEM: BOX BOUNDS");
  double xlo = 0.0, xhi = 0.0;
  std::istringstream(next_line(in, "the box")) >> xlo >> xhi;
  next_line(in, "the box");
  next_line(in, "the box");
  const std::string head = next_line(in, "the atoms");
  expect_item(head, "ITEM: ATOMS");

  std::istringstream names(head.substr(11));
  std::vector<std::string> columns;
  for (std::string name; names >> name;) columns.push_back(name);
  auto column = [&columns](const std::string &name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::runtime_error("the dump has no column " + name);
    return (int) (it - columns.begin());
  };
  const int ctype = column("type"), cx = column("x"), cy = column("y"), cz = column("c_coord");

  std::vector<std::array<double, 3>> pos(natoms);
  std::vector<int> type(natoms), mask(natoms);
  std::vector<double> z(natoms);
  std::vector<std::string> fields(columns.size());
  for (int i = 0; i < natoms; i++) {
    std::istringstream line(next_line(in, "all atoms are read"));
    for (auto &f : fields)
      if (!(line >> f)) throw std::runtime_error("an atom line has fewer columns than the header");
    type[i] = (int) to_long(fields[ctype]);
    pos[i] = {to_double(fields[cx]), to_double(fields[cy]), 0.0};
    z[i] = to_double(fields[cz]);
    mask[i] = type[i] == opt.bulk ? 1 : 0;
  }

  // the wall sums as the compute reduces them, the atoms in file order
  double wall[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < natoms; i++) {
    if (type[i] == opt.bottom) {
      wall[0] += pos[i][1];
      wall[1] += 1.0;
    }
    if (type[i] == opt.top) {
      wall[2] += pos[i][1];
      wall[3] += 1.0;
    }
  }
  if (wall[1] == 0.0 || wall[3] == 0.0) throw std::runtime_error("a frame has no bottom or no top wall atoms");
  const double length = xhi - xlo, spacing = length / wall[1];
  const double band = opt.band > 0.0 ? opt.band : DislocationCoreRule::default_band(spacing);
  const double gap = opt.gap > 0.0 ? opt.gap : DislocationCoreRule::default_gap(spacing);
  const double y_int = DislocationCoreRule::interface_y(wall);

  std::vector<const double *> x(natoms);
  for (int i = 0; i < natoms; i++) x[i] = pos[i].data();
  std::vector<double> u;
  DislocationCoreRule::select_defects(natoms, x.data(), mask.data(), 1, z.data(), y_int, band, opt.ideal, xlo,
                                      length, u);
  std::sort(u.begin(), u.end());
  const DislocationCoreRule::Core core = DislocationCoreRule::find_core(u, length, gap);
  std::printf("%ld %.17g %.17g %.17g %d %d %d\n", timestep, y_int, xlo + core.x, core.width, core.ndefects,
              core.ncore, core.nclusters);
}

}    // namespace

int main(int argc, char **argv)
{
  try {
    if (argc < 5 || (argc - 5) % 2 != 0)
      throw std::runtime_error("usage: core_rule_check DUMP BULK-TYPE BOTTOM-TYPE TOP-TYPE [band B] [gap G] "
                               "[ideal Z]");
    Options opt;
    opt.bulk = (int) to_long(argv[2]);
    opt.bottom = (int) to_long(argv[3]);
    opt.top = (int) to_long(argv[4]);
    for (int i = 5; i < argc; i += 2) {
      const std::string key = argv[i], value = argv[i + 1];
      if (key == "band")
        opt.band = to_double(value);
      else if (key == "gap")
        opt.gap = to_double(value);
      else if (key == "ideal")
        opt.ideal = (int) to_long(value);
      else
        throw std::runtime_error("unknown keyword '" + key + "'");
    }
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string("cannot read ") + argv[1]);
    int nframes = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.empty()) continue;
      expect_item(line, "ITEM: TIMESTEP");
      check_frame(in, opt);
      nframes++;
    }
    if (nframes == 0) throw std::runtime_error(std::string(argv[1]) + " holds no frame");
  } catch (const std::exception &err) {
    std::fprintf(stderr, "core_rule_check: %s\n", err.what());
    return 1;
  }
  return 0;
}
