// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpPackagePaths.h
  \brief Where the tools find the package's configuration and data: installed or in the source tree.

  The package root holds config/ and data/, as the repository does. It is, in order:
  0. the root given to vpSetPackageRoot() before the first call (the Python module gives the
     share folder of the prefix it is installed in: its interpreter is not in that prefix's bin);
  1. the installed root, <prefix>/share/visp_proximity, found from the running executable
     (/proc/self/exe in <prefix>/bin, and the path from bin to that folder compiled in), when it
     holds config/paper.yaml: an installed tool, wherever the prefix was moved and whatever the
     current directory;
  2. the source tree the program was built from (a build-tree run: developers, tests).
  An explicit path (--config, an absolute robot.model_file) is always used as given.
*/
#pragma once

#include <string>

/*! Makes \p root the package root (step 0 of the file's description) when it holds
    config/paper.yaml; must be called before the first vpPackageRoot() (which fixes the root for the
    process). \return true when \p root was taken. */
bool vpSetPackageRoot(const std::string &root);
/*! The package root (see the file's description), without a trailing '/'. */
std::string vpPackageRoot();
/*! The default configuration, vpPackageRoot()/config/paper.yaml. */
std::string vpDefaultConfigFile();
/*! \p path as given when it is empty or absolute, else vpPackageRoot()/path (the configuration's
    relative paths, e.g. robot.model_file: data/panda.yaml, are relative to the package root). */
std::string vpPackagePath(const std::string &path);
