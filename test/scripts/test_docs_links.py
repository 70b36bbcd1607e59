#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""The documentation's links and code hold: ctest docs_links.

  test_docs_links.py <source-dir>

Checks, in README.md and every docs/*.md (not the generated results under docs/sweeps/ and
docs/domains/, which link only their own figures):
  - every relative link [text](target) resolves to a file or folder of the tree, and its #anchor,
    if any, to a heading of the target (GitHub's rule: lower case, punctuation dropped, spaces to -);
  - every page of docs/*.md is linked from the README (the README is the entry);
  - every ```cpp block of the README is, line by line, in docs/examples/getting_started.cpp
    (compiled and run as the ctest docs_getting_started), so the README's code compiles.
Prints each problem with its file and line; exit code 1 when there is any, 0 otherwise.
"""
import pathlib
import re
import sys

LINK = re.compile(r'(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)')


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r'[^\w\- ]', '', s)  # keeps letters, digits, _, - and spaces
    return s.replace(' ', '-')


def anchors(path):
    out, fence = set(), False
    counts = {}
    for line in path.read_text(encoding='utf-8').splitlines():
        if line.startswith('```'):
            fence = not fence
        if not fence and re.match(r'#{1,6} ', line):
            s = slug(line.lstrip('#'))
            n = counts.get(s, 0)
            counts[s] = n + 1
            out.add(s if n == 0 else f'{s}-{n}')
    return out


def links(path):
    fence = False
    for no, line in enumerate(path.read_text(encoding='utf-8').splitlines(), 1):
        if line.startswith('```'):
            fence = not fence
            continue
        if fence:
            continue
        line = re.sub(r'`[^`]*`', '', line)  # code spans are not links
        for m in LINK.finditer(line):
            yield no, m.group(1) or m.group(2)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = pathlib.Path(sys.argv[1]).resolve()
    readme = root / 'README.md'
    pages = [readme] + sorted((root / 'docs').glob('*.md'))
    problems = []
    linked_from_readme = set()
    for page in pages:
        for no, target in links(page):
            if re.match(r'^[a-z][a-z0-9+.-]*:', target):  # https:, mailto: ...
                continue
            where = f'{page.relative_to(root)}:{no}'
            file_part, _, anchor = target.partition('#')
            dest = page if not file_part else (page.parent / file_part).resolve()
            if not dest.exists():
                problems.append(f'{where}: link to {target}: no such file or folder')
                continue
            if page == readme and dest.suffix == '.md':
                linked_from_readme.add(dest)
            if anchor:
                if dest.is_dir() or dest.suffix != '.md':
                    problems.append(f'{where}: link to {target}: an anchor into a non-markdown target')
                elif anchor not in anchors(dest):
                    problems.append(f'{where}: link to {target}: no heading with anchor #{anchor} in '
                                    f'{dest.relative_to(root)}')
    for page in pages[1:]:
        if page.resolve() not in linked_from_readme:
            problems.append(f'{page.relative_to(root)}: not linked from README.md')
    example_file = root / 'docs/examples/getting_started.cpp'
    if not example_file.is_file():
        problems.append(f'{example_file.relative_to(root)}: missing (the README\'s C++ is checked against it)')
    example = example_file.read_text(encoding='utf-8') if example_file.is_file() else ''
    example_lines = {l.strip() for l in example.splitlines()}
    block, start = None, 0
    for no, line in enumerate(readme.read_text(encoding='utf-8').splitlines(), 1):
        if block is None and line.strip() == '```cpp':
            block, start = [], no
        elif block is not None and line.strip() == '```':
            for k, l in block:
                if l.strip() and l.strip() not in example_lines:
                    problems.append(f'README.md:{k}: code line not in docs/examples/getting_started.cpp '
                                    f'(the compiled getting-started code): {l.strip()}')
            block = None
        elif block is not None:
            block.append((no, line))
    for p in problems:
        print(p)
    print(f'docs_links: {len(pages)} pages, {len(problems)} problem(s)')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
