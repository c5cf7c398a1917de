#pragma once
/// Reads a YAML case, applies `--set` overrides, validates it against the schema
/// (fedem/io/case_schema.hpp), fills the defaults and returns the YAML-free scene description.
/// Every error is a fedem::InputError whose message starts with `FILE:LINE: KEY.PATH:` (or
/// `FILE: KEY.PATH (--set):` for a value given on the command line).
#include <string>
#include <vector>

#include "fedem/scene/case_description.hpp"

namespace fedem::io {

/// Load the case file at `path`. `overrides` are `key.path=value` strings (value in YAML
/// syntax), applied to the tree before validation.
scene::CaseDescription load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same from text; `source` names it in messages, relative file names resolve against `base_dir`.
scene::CaseDescription load_case_text(const std::string& text, const std::string& source,
                                      const std::vector<std::string>& overrides = {}, const std::string& base_dir = ".");

/// Read a file sample's spheres into c.sample (no-op for generated samples). InputError names
/// the file and line of a malformed entry.
void read_sample_data(scene::CaseDescription& c);

/// Total RAM of the machine from /proc/meminfo [bytes]; 0 if unknown.
double machine_memory_bytes();

/// Throw InputError naming `c.source` if the memory estimate exceeds
/// run.max_memory_fraction × `available_bytes` (0: no check).
void check_memory(const scene::CaseDescription& c, double available_bytes);

}  // namespace fedem::io
