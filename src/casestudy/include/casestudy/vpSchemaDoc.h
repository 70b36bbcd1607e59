// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSchemaDoc.h
  \brief The documentation generated from the schemas of the input files (src/common/vpYamlSchema.h):
  the README's reference tables and the fuzz dictionary test/fuzz/config.dict. A test compares
  them with the committed text; `vpprox_case --print-schema config|panda|sweep|dict` prints them, and
  `--print-schema yaml` the configuration file with its key comments regenerated.
*/
#pragma once

#include <string>

/*! The markdown reference of \p which: "config" (config/paper.yaml), "panda" (data/panda.yaml) or
    "sweep" (the sweep files, config/sweeps/).
    \throw std::invalid_argument for another name. */
std::string vpSchemaMarkdown(const std::string &which);
/*! The libFuzzer dictionary of every input file: the keys and names of both schemas, the sweep
    files' keys, and YAML tokens. */
std::string vpSchemaFuzzDictionary();
/*! \p readme with the text between `<!-- schema:<which> begin -->` and `<!-- schema:<which> end -->`
    replaced by vpSchemaMarkdown(which). \throw std::invalid_argument if a marker is missing. */
std::string vpSchemaUpdateReadme(const std::string &readme, const std::string &which);
/*! The configuration file \p path (config/paper.yaml) with its comment blocks of keys and rules
    regenerated from the schema (vpCaseConfigUpdateComments). \throw vpConfigError when the file
    cannot be read or a block's markers are missing. */
std::string vpSchemaUpdateYamlFile(const std::string &path);
