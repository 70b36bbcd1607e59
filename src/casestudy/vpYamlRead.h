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

namespace vpYamlRead
{
using namespace vpYamlSchema;
}  // namespace vpYamlRead
