#pragma once
/// The case-file schema (STYLE §15): every YAML key once, with its type, default, unit, range
/// and meaning. The loader validates against this table and fills its defaults; the case
/// reference (docs/case_reference.md) is generated from it by schema_markdown().
///
/// Key paths use `.` between map keys and `[]` for list items: `stages[].walls[].stress`.
#include <string>
#include <string_view>
#include <vector>

namespace fedem::io {

enum class KeyType {
  kSection,     ///< a map of further keys
  kList,        ///< a list of maps (its items are the section `path[]`)
  kBool,
  kInt,
  kReal,
  kString,
  kChoice,      ///< a string out of `choices` (separated by '|')
  kVec3,        ///< a list of three reals
  kStringList,  ///< a list of strings
};

enum class Presence {
  kRequired,  ///< must be given (when its parent is present)
  kOptional,  ///< may be absent; absent means "not used"
  kDefault,   ///< filled with `default_value` when absent (a section is created empty)
};

/// One key of the schema.
struct KeySpec {
  std::string_view path;
  KeyType type;
  Presence presence;
  std::string_view default_value;  ///< YAML text (kDefault)
  std::string_view unit;           ///< SI unit, "-" for dimensionless, "" for none
  double min;                      ///< numeric range (ignored for non-numbers)
  double max;
  bool min_open;                   ///< range excludes `min`
  bool max_open;                   ///< range excludes `max`
  std::string_view choices;        ///< kChoice: "a|b|c"
  std::string_view meaning;
};

/// The schema, sections before their keys, in documentation order.
const std::vector<KeySpec>& case_schema();

/// The key with this pattern path, or nullptr.
const KeySpec* find_key(std::string_view path);

/// Human-readable range, e.g. "> 0", "[0, 1)", "" when unbounded.
std::string range_text(const KeySpec& key);

/// The case reference in Markdown (docs/case_reference.md is this text).
std::string schema_markdown();

}  // namespace fedem::io
