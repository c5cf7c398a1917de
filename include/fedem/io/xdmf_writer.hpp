#pragma once
/// XDMF 3 companion of an output file, so ParaView opens the stage-end snapshots: a temporal
/// collection with, per snapshot, the particles (Polyvertex) and the mesh (Hexahedron, deformed
/// positions) whose arrays are HDF5 datasets of the output (referenced by its file name, so
/// keep both files in one folder).
#include <string>
#include <vector>

namespace fedem::io {

/// One snapshot group of the output and the sizes of its arrays.
struct XdmfSnapshot {
  std::string group;   ///< e.g. "/snapshots/stage_000"
  std::string name;    ///< stage name
  double time = 0.0;   ///< [s]
  long particles = 0;  ///< 0 = no particle arrays
  long nodes = 0;      ///< 0 = no mesh arrays
  long elements = 0;
};

/// The XDMF text for `snapshots` stored in the HDF5 file `h5_name` (a path relative to the XDMF file).
std::string xdmf_text(const std::string& h5_name, const std::vector<XdmfSnapshot>& snapshots);

/// Write it to `path` (through a temporary file and a rename: never half-written).
void write_xdmf(const std::string& path, const std::string& h5_name, const std::vector<XdmfSnapshot>& snapshots);

}  // namespace fedem::io
