// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpYamlRead.h
  \brief Internal (not installed): the strict YAML reading of the case-study files (configuration
  and sweep files) is the project's one schema machinery, src/common/vpYamlSchema.h, also used by
  the simulation library for data/panda.yaml. Its readers throw vpYamlSchema::Error; the
  case-study loaders turn it into vpConfigError at their entry points.
*/
#pragma once

#include "../common/vpYamlSchema.h"

#include <casestudy/vpCaseConfig.h>

#include <algorithm>
#include <string>
#include <vector>

namespace vpYamlRead
{
using namespace vpYamlSchema;

/*! The names of the two laws, as the files write them. */
inline const std::vector<std::string> &lawNames()
{
  static const std::vector<std::string> names{"classical", "new"};
  return names;
}

/*! A list of 1 to allowed.size() names among \p allowed, each at most once (sweep.arrays,
    domain.arrays, domain.budget.parameters); \p noun names one of them in the refusal. */
inline std::vector<std::string> readNameList(const Reader &R, const YAML::Node &n, const std::string &path,
                                             const std::vector<std::string> &allowed, const std::string &what,
                                             const std::string &noun)
{
  std::vector<std::string> out;
  const auto items = readList(R, n, path, 1, allowed.size(), what);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string p = indexPath(path, i);
    const std::string a = readEnum(R, items[i], p, allowed);
    if (std::find(out.begin(), out.end(), a) != out.end())
      R.fail(items[i], p, "value '" + a + "' is repeated; allowed: each " + noun + " at most once");
    out.push_back(a);
  }
  return out;
}

/*! The arrays a file runs (sweep.arrays, domain.arrays): every array of \p cfg when the key is
    absent, else a list of its array names, each at most once. */
inline std::vector<std::string> readArraysOrAll(const vpCaseConfig &cfg, const Value &v, const Where &w)
{
  std::vector<std::string> names;
  for (const auto &a : cfg.arrays) names.push_back(a.name);
  if (!v.present) return names;
  return readNameList(w.R, v.node, w.path, names, "arrays of " + cfg.source_name, "array");
}

/*! A list of 1 or 2 laws among classical, new, without repeats (control.laws, sweep.laws). */
inline std::vector<vpCaseLaw> readLawList(const Reader &R, const YAML::Node &n, const std::string &path)
{
  std::vector<vpCaseLaw> laws;
  const auto items = readList(R, n, path, 1, 2, "laws among classical, new");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string p = indexPath(path, i);
    const vpCaseLaw law = readEnum(R, items[i], p, lawNames()) == "classical" ? vpCaseLaw::classical : vpCaseLaw::newLaw;
    if (std::find(laws.begin(), laws.end(), law) != laws.end())
      R.fail(items[i], p, "value '" + items[i].Scalar() + "' is repeated; allowed: each law at most once");
    laws.push_back(law);
  }
  return laws;
}
}  // namespace vpYamlRead
