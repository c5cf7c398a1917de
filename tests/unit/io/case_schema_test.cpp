// The schema table is consistent and docs/case_reference.md is the Markdown generated from it.
#include "fedem/io/case_schema.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <yaml-cpp/yaml.h>

namespace {

using fedem::io::KeyType;
using fedem::io::Presence;

TEST(CaseSchema, EveryKeyHasAParentSectionAndAMeaning) {
  std::set<std::string> sections{""};
  std::set<std::string> seen;
  for (const auto& k : fedem::io::case_schema()) {
    const std::string path(k.path);
    EXPECT_TRUE(seen.insert(path).second) << "duplicate key " << path;
    EXPECT_FALSE(k.meaning.empty()) << path;
    const auto dot = path.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : path.substr(0, dot);
    EXPECT_TRUE(sections.count(parent)) << path << ": its section is not declared before it";
    if (k.type == KeyType::kSection) sections.insert(path);
    if (k.type == KeyType::kList) sections.insert(path + "[]");
  }
}

TEST(CaseSchema, DefaultsParseAndLieInTheirRange) {
  for (const auto& k : fedem::io::case_schema()) {
    if (k.presence != Presence::kDefault || k.type == KeyType::kSection) continue;
    const YAML::Node v = YAML::Load(std::string(k.default_value));
    if (k.type == KeyType::kReal || k.type == KeyType::kInt) {
      const double x = v.as<double>();
      EXPECT_TRUE(k.min_open ? x > k.min : x >= k.min) << k.path;
      EXPECT_TRUE(k.max_open ? x < k.max : x <= k.max) << k.path;
    }
    if (k.type == KeyType::kChoice) {
      std::string choices = "|";
      choices.append(k.choices).append("|");
      std::string value = "|";
      value.append(v.as<std::string>()).append("|");
      EXPECT_NE(choices.find(value), std::string::npos) << k.path;
    }
    if (k.type == KeyType::kVec3) {
      EXPECT_EQ(v.size(), 3u) << k.path;
    }
  }
}

TEST(CaseSchema, CommittedReferenceMatchesTheGeneratedOne) {
  std::ifstream in(std::string(FEDEM_SOURCE_DIR) + "/docs/case_reference.md");
  ASSERT_TRUE(in) << "docs/case_reference.md is missing; regenerate it with fedem-run --schema-markdown";
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), fedem::io::schema_markdown())
      << "docs/case_reference.md is out of date: fedem-run --schema-markdown > docs/case_reference.md";
}

}  // namespace
