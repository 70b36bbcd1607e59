#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Doxygen input filter of the public headers (FILTER_PATTERNS in Doxyfile.in).

  doxygen_filter.py <header>     prints the header with its comments' abbreviations protected

With JAVADOC_AUTOBRIEF / QT_AUTOBRIEF a brief description ends at the first period followed by a
space, so "v = -lambda L^+ e (classical, eq. (12)) or ..." became "v = -lambda L^+ e (classical,
eq.". Doxygen's escape for a period that does not end a sentence is a backslash and a space
("eq.\\ (12)"): this filter writes it after the abbreviations eq., eqs., Fig., Figs., Sec., e.g.,
i.e., cf., vs. and resp., and after the dot product of "n . x", in documentation comments (/*! ... */, //! and //!<), outside code
blocks (\\code ... \\endcode) and formulas (\\f$ ... \\f$, \\f[ ... \\f]), where Doxygen would show
the backslash. The line count is unchanged, so warnings keep the header's line numbers. The
headers themselves are not changed: their comments stay plain text.
"""
import re
import sys

ABBREV = re.compile(r'(?<![\w.])(eqs?|Figs?|Sec|e\.g|i\.e|cf|vs|resp)\.( (?=\S)|$)')
SPACED_DOT = re.compile(r'(?<= )\.(?= )')  # the dot product of 'n . x', not a sentence's end
INLINE_FORMULA = re.compile(r'(\\f\$.*?\\f\$)')


def protect(text):
    # Inline formulas are left alone; the rest gets the escaped periods.
    parts = INLINE_FORMULA.split(text)
    return ''.join(p if p.startswith('\\f$') else SPACED_DOT.sub('.\\\\', ABBREV.sub(r'\1.\\ ', p))
                   for p in parts)


def main():
    with open(sys.argv[1], encoding='utf-8') as f:
        lines = f.read().split('\n')
    in_doc = in_code = in_formula = False
    out = []
    for line in lines:
        doc_here = in_doc
        if not in_doc and ('/*!' in line):
            in_doc = doc_here = True
        if not doc_here and ('//!' in line):
            doc_here = True
        if doc_here and not in_code and not in_formula and '\\code' not in line and '\\f[' not in line:
            head, sep, comment = line.partition('//!') if not in_doc else ('', '', line)
            line = head + sep + protect(comment) if sep else protect(line)
        if '\\code' in line:
            in_code = True
        if '\\endcode' in line:
            in_code = False
        if '\\f[' in line:
            in_formula = True
        if '\\f]' in line:
            in_formula = False
        if in_doc and '*/' in line:
            in_doc = False
        out.append(line)
    sys.stdout.write('\n'.join(out))


if __name__ == '__main__':
    main()
