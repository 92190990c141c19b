// Readers of the ground-truth symmetry files of the benchmark sets (formats in the data root's
// README.md and the header of datasets.txt), turned into one list of
// symmetric vertex pairs (x, T(x)) of the INPUT mesh (0-based input vertex indices).
//
//   tosca-sym        files {X.vts, X.sym.vts}: line k of each holds a 1-based vertex id, and
//                    (vts[k], sym[k]) is a symmetric pair: pair k is (vts[k] - 1, sym[k] - 1).
//   landmark-orbits  files {LANDMARKS, ORBITS}. LANDMARKS (<id>.vts or 1.pid): landmark k is
//                    line k, its first column the 0-based vertex id (the rest, coordinates,
//                    is ignored). ORBITS (<class>.sym.info): after optional blank lines, one
//                    orbit per line, as 0-based landmark indices (line numbers of LANDMARKS
//                    counted from 0: the files use indices 0 .. L-1), up to the first blank
//                    line; what follows lists landmarks on the symmetry axis and is not read
//                    for pairs. Every ordered pair of distinct landmarks of one orbit is a
//                    pair (a 2-element orbit gives 2 pairs, an 8-element orbit 56).
//   involution       files {sym.txt}: V numbers (any whitespace, %e format accepted); entry i
//                    (1-based) is the 1-based vertex symmetric to vertex i: pair (i - 1,
//                    entry - 1) for every i.
//
// Pairs with T(x) = x (points on the symmetry axis, the involution's fixed points) are
// counted in fixed_points and left out: the evaluation asks for a symmetric image elsewhere,
// and rsym reports no sample as its own image.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace rsym {

struct SymmetryTruth {
  std::vector<std::array<int, 2>> pairs;  // (x, T(x)), 0-based input vertices, x != T(x)
  long fixed_points = 0;                  // truth entries with T(x) = x, not in `pairs`
};

// How many files a format (as named in datasets.txt) takes: 2, 2, 1 above; 0 for an unknown one.
int symmetry_truth_file_count(const std::string& format);

// Reads the truth files of one shape. `files` are paths as they are to be opened (already
// joined with the data root), in the order listed above; num_input_vertices is the vertex
// count of the input mesh, which every vertex id must be below.
// Throws InvalidInputException with a one-line message naming the file (and the line, as
// "FILE:LINE: problem") on an unknown format, a wrong number of files, a missing or
// unreadable file, a token that is not a valid index, or an index out of range.
SymmetryTruth read_symmetry_truth(const std::string& format, const std::vector<std::string>& files,
                                  long num_input_vertices);

}  // namespace rsym
