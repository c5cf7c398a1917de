#pragma once
/// Reader of Gmsh MSH 4.1 ASCII meshes made of 8-node hexahedra (Gmsh element type 5), for
/// structures the geogrid generator does not make (DESIGN §1.3).
///
/// What is read:
///   $MeshFormat   must be "4.1 0 <size>" (ASCII); binary files and other versions are refused
///   $PhysicalNames  names of physical groups (a group without a name is called "<dim>_<tag>")
///   $Entities     which physical groups each point, curve, surface and volume belongs to
///   $Nodes        coordinates (parametric coordinates, if any, are skipped)
///   $Elements     hexahedra (type 5) in volumes; points (15), lines (1), triangles (2) and
///                 quadrangles (3) in lower-dimensional entities, used only for node sets
///   other sections ($Periodic, $NodeData, ...) are skipped.
///
/// Gmsh's hexahedron numbering is the one drawn in mesh.hpp, so connectivity is copied as is.
/// Physical groups become sets named by their physical name:
///   volume group   → element set (its hexahedra, in file order) and node set (their nodes)
///   lower groups   → node set (the nodes of their elements); a name given to groups of several
///                    dimensions gets the union of their nodes
/// Nodes no hexahedron uses are dropped; mesh node ids follow the order of first appearance in
/// $Nodes. Elements are untagged (MemberTag::kNone, member_index −1).
///
/// Every error is an InputError "<source>:<line>: <what>" naming the file and line.
#include <iosfwd>
#include <string>

#include "fedem/fe/mesh.hpp"

namespace fedem::fe {

struct GmshReadOptions {
  double length_scale = 1.0;  ///< multiplies every coordinate (1e-3 for a file drawn in mm)
};

/// Reads an MSH 4.1 ASCII text from `in`; `source` names it in error messages.
Mesh read_gmsh(std::istream& in, const std::string& source, const GmshReadOptions& options = {});

/// Opens and reads the file at `path` (InputError if it cannot be opened).
Mesh read_gmsh_file(const std::string& path, const GmshReadOptions& options = {});

}  // namespace fedem::fe
