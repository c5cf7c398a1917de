#pragma once
/// XDMF 3 companion of an output file, so ParaView opens the stage-end snapshots: a temporal
/// collection with, per snapshot, the particles (Polyvertex, one vertex cell per sphere) and the
/// mesh (Hexahedron, deformed positions) whose arrays are HDF5 datasets of the output
/// (referenced by its file name, so keep both files in one folder).
///
/// The element stress goes out as six scalar cell attributes (stress_xx … stress_xy), not as one
/// Tensor6: XDMF orders a symmetric tensor xx xy xz yy yz zz, VTK's 6-component arrays are
/// xx yy zz xy yz xz, and ParaView's XDMF 3 reader passes the columns through unchanged, so no
/// single column order is labelled right by every reader.
#include <array>
#include <string>
#include <vector>

namespace fedem::io {

/// Names of the per-component stress datasets and attributes, in the Voigt order of
/// /snapshots/stage_NNN/mesh/stress (xx yy zz yz xz xy) [Pa].
inline constexpr std::array<const char*, 6> kStressComponentNames{"stress_xx", "stress_yy", "stress_zz",
                                                                   "stress_yz", "stress_xz", "stress_xy"};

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
