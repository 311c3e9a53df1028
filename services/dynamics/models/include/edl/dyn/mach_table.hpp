// Drag coefficient as a function of Mach number, tabulated.
//
// The Mars Pathfinder 70 deg sphere-cone table in
// scenarios/data/pathfinder_cd.csv comes from the pre-flight aerodynamic
// database as traced along the flight (Spencer et al., "Mars Pathfinder
// Entry, Descent, and Landing Reconstruction", J. Spacecraft and Rockets
// 36(3), 1999).
#pragma once

#include <string>
#include <vector>

namespace edl::dyn {

class MachTable {
 public:
  // Empty table; Evaluate() on it throws std::logic_error. Exists so that
  // configuration structs can be default-constructed (PointMassDynamics
  // rejects an empty table).
  MachTable() = default;

  // Throws std::invalid_argument, naming the offending row (0-based), unless:
  // the vectors have the same size >= 1, every value is finite, Mach is
  // strictly increasing and CD >= 0.
  MachTable(std::vector<double> mach, std::vector<double> cd);

  // Linear interpolation in Mach. Beyond either end the end value is held
  // constant (no extrapolation): CD(M) = cd.front() for M <= mach.front(),
  // cd.back() for M >= mach.back(). A one-row table is a constant CD.
  // NaN in gives NaN out.
  double Evaluate(double mach) const;

  // Reads a CSV file: first data line is the header "mach,cd", then one
  // "mach,cd" pair per line. '#' starts a comment (to end of line); blank
  // lines and surrounding whitespace are ignored. Throws std::invalid_argument
  // naming the file (as given) and the line, e.g.
  //   "pathfinder_cd.csv:7: expected 2 numbers 'mach,cd', got '1.5,abc'";
  // a file that cannot be opened is an error naming its path.
  static MachTable FromCsvFile(const std::string& path);

  bool empty() const { return mach_.empty(); }
  const std::vector<double>& mach() const { return mach_; }
  const std::vector<double>& cd() const { return cd_; }

 private:
  std::vector<double> mach_;
  std::vector<double> cd_;
};

}  // namespace edl::dyn
