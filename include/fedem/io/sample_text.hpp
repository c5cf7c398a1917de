#pragma once
/// Plain-text samples: one sphere per line, `x y z r` in metres (as YADE exports), '#'
/// starts a comment.
#include <string>
#include <vector>

#include "fedem/core/types.hpp"

namespace fedem::io {

struct SphereRecord {
  Vec3 position;  ///< [m]
  double radius;  ///< [m]
};

/// Read `x y z r` lines. Throws InputError naming the file and line of a malformed entry.
std::vector<SphereRecord> read_sample_text(const std::string& path);
/// Write `x y z r` lines with full precision (round trips exactly). Refuses to overwrite an
/// existing file unless `overwrite`.
void write_sample_text(const std::string& path, const std::vector<SphereRecord>& spheres, bool overwrite = false);

}  // namespace fedem::io
