// Checks docs/case-format.md against the loader: every key the loader accepts has a row in a
// table of the document (first column, `key.path` in backticks), no row names a key the loader
// does not know, and the complete example in the document loads.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "hywave/errors.hpp"
#include "hywave/io/case_loader.hpp"

namespace hywave {
namespace {

std::string read_doc() {
  std::ifstream in(HYWAVE_SOURCE_DIR "/docs/case-format.md");
  EXPECT_TRUE(in) << "cannot open docs/case-format.md";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Keys in the first column of the document's tables: lines "| `key` | ...".
std::set<std::string> documented_keys(const std::string& doc) {
  std::set<std::string> keys;
  std::istringstream lines(doc);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const auto end = line.find('`', 3);
    if (end != std::string::npos) keys.insert(line.substr(3, end - 3));
  }
  return keys;
}

TEST(CaseFormatDoc, EveryKnownKeyIsDocumented) {
  const std::set<std::string> documented = documented_keys(read_doc());
  ASSERT_FALSE(documented.empty());
  for (const std::string& key : known_case_keys()) {
    EXPECT_TRUE(documented.count(key)) << "key not documented in docs/case-format.md: " << key;
  }
}

TEST(CaseFormatDoc, EveryDocumentedKeyIsKnown) {
  const std::vector<std::string> known = known_case_keys();
  for (const std::string& key : documented_keys(read_doc())) {
    EXPECT_NE(std::find(known.begin(), known.end(), key), known.end())
        << "docs/case-format.md documents a key the loader does not accept: " << key;
  }
}

TEST(CaseFormatDoc, ExampleLoads) {
  const std::string doc = read_doc();
  const auto begin = doc.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  try {
    const Case c = load_case_from_string(doc.substr(begin + 8, end - begin - 8), "example");
    EXPECT_EQ(c.name, "dam_break");
    EXPECT_EQ(c.fluid_blocks.size(), 1u);
    EXPECT_EQ(c.probes.size(), 3u);
  } catch (const InputError& e) {
    FAIL() << "example in docs/case-format.md does not load: " << e.what();
  }
}

}  // namespace
}  // namespace hywave
