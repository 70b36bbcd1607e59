// SPDX-License-Identifier: GPL-2.0-or-later
// The documentation generated from the input files' schemas, see vpSchemaDoc.h.
#include <casestudy/vpSchemaDoc.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpSweep.h>

#include <stdexcept>
#include <vector>

#include "../sim/vpPandaModelSchema.h"
#include "vpYamlRead.h"

std::string vpSchemaMarkdown(const std::string &which)
{
  if (which == "config")
    return vpCaseConfigSchemaMarkdown();
  if (which == "panda")
    return vpPandaModelSchema::schema().markdown();
  if (which == "sweep")
    return vpSweepSchemaMarkdown();
  throw std::invalid_argument("no schema '" + which + "'; allowed: config, panda, sweep");
}

std::string vpSchemaFuzzDictionary()
{
  std::vector<std::string> words = vpCaseConfigFuzzWords();
  auto add = [&](const std::string &w) {
    for (const auto &x : words)
      if (x == w)
        return;
    words.push_back(w);
  };
  for (const auto &w : vpPandaModelSchema::schema().words())
    add(w);
  for (const auto &w : vpSweepFuzzWords())
    add(w);
  // Names used by config/paper.yaml and keys that --set addresses.
  for (const char *w : {"minimal", "redundant", "[id=", "franka_panda"})
    add(w);
  std::string out = "# libFuzzer dictionary of every input file (config/paper.yaml, data/panda.yaml, the sweep files).\n"
                    "# Generated from the schemas: vpprox_case --print-schema dict > test/fuzz/config.dict\n";
  for (const auto &w : words)
    out += "\"" + w + "\"\n";
  // YAML tokens
  for (const char *t : {"\": \"", "\"- \"", "\"[\"", "\"]\"", "\"{\"", "\"}\"", "\", \"", "\"&a \"", "\"*a\"",
                        "\"!!str \"", "\"!!float \"", "\".nan\"", "\".inf\"", "\"-.inf\"", "\"true\"", "\"false\"",
                        "\"~\"", "\"null\"", "\"|\\x0a\"", "\"'\"", "\"\\\"\"", "\"? \"", "\"---\\x0a\"", "\"1e-400\"",
                        "\"1e300\"", "\"\\\"0.8\\\"\""})
    out += std::string(t) + "\n";
  return out;
}

std::string vpSchemaUpdateReadme(const std::string &readme, const std::string &which)
{
  const std::string begin = "<!-- schema:" + which + " begin -->\n";
  const std::string end = "<!-- schema:" + which + " end -->";
  const std::size_t b = readme.find(begin);
  const std::size_t e = readme.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b)
    throw std::invalid_argument("README: no markers " + begin + " ... " + end);
  return readme.substr(0, b + begin.size()) + vpSchemaMarkdown(which) + readme.substr(e);
}

std::string vpSchemaUpdateYamlFile(const std::string &path)
{
  std::string text;
  try {
    text = vpYamlSchema::readTextFile(path);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
  return vpCaseConfigUpdateComments(text, path);
}
