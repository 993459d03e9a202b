#pragma once
/// \file TetGenRun.h
/// TetGen, run where its failures cannot take galm down. TetGen reports most failures by
/// throwing an int, but Debian's libtet is built with its assertions on, and some inputs
/// (edges it cannot recover by flips in nearly degenerate boundaries) end in assert(0),
/// which aborts the process. galm never ends with a crash, so TetGen runs in a child
/// process (fork): the child tetrahedralizes and sends its output back through a pipe;
/// an abort or a signal in the child becomes a clear Error(Meshing) in galm. fork copies
/// the address space lazily, so the input costs nothing to hand over; the output is sent
/// once, at about 80 bytes per tet (a small share of the fill's time).

#include <string>
#include <vector>

class tetgenio;

namespace galm::volume {

/// What TetGen made: points (3 coordinates each; the input's first, unmoved with -Y),
/// tets (4 point indices each) and each tet's neighbours (-1: none; TetGen's -n).
struct TetGenOutput {
  std::vector<double> points;      ///< x, y, z per point
  std::vector<int> tets;           ///< 4 point indices per tet
  std::vector<int> neighbours;     ///< 4 per tet: the tet across the face opposite corner j
  double seconds = 0;              ///< wall time of tetrahedralize() in the child
  int pointCount() const { return int(points.size() / 3); }  ///< points
  int tetCount() const { return int(tets.size() / 4); }      ///< tets
};

/// The message of TetGen's error code `code`.
std::string tetgenMessage(int code);

/// Runs TetGen with `switches` (which must hold `n`) on `in`, in a child process. Throws
/// Error(Meshing) with TetGen's message if it fails, or with the signal if it aborts.
TetGenOutput runTetGen(const std::string& switches, tetgenio& in);

}  // namespace galm::volume
