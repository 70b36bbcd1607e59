// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSchemaDoc.h
  \brief The documentation generated from the schemas of the input files (src/common/vpYamlSchema.h):
  the README's reference tables and the fuzz dictionary test/fuzz/config.dict. A test compares
  them with the committed text; `vpprox_case --print-schema config|panda|dict` prints them.
*/
#pragma once

#include <string>

/*! The markdown reference of \p which: "config" (config/paper.yaml) or "panda" (data/panda.yaml).
    \throw std::invalid_argument for another name. */
std::string vpSchemaMarkdown(const std::string &which);
/*! The libFuzzer dictionary of every input file: the keys and names of both schemas, the sweep
    files' keys, and YAML tokens. */
std::string vpSchemaFuzzDictionary();
/*! \p readme with the text between `<!-- schema:<which> begin -->` and `<!-- schema:<which> end -->`
    replaced by vpSchemaMarkdown(which). \throw std::invalid_argument if a marker is missing. */
std::string vpSchemaUpdateReadme(const std::string &readme, const std::string &which);
