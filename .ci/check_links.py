#!/usr/bin/env python3
"""Every relative markdown link in README.md and docs/*.md points at a file that exists
(and, for #anchors into .md files, at a heading that exists). Run from the repo root."""
import re, sys, pathlib
def slug(h):
    h = h.strip().lower()
    h = re.sub(r'[^\w\- ]', '', h)   # GitHub: drop punctuation except - and _
    return h.replace(' ', '-')
def anchors(path):
    out, fence = set(), False
    for line in path.read_text().splitlines():
        if line.startswith('```'): fence = not fence
        elif not fence and line.startswith('#'):
            out.add(slug(line.lstrip('#')))
    return out
bad = 0
files = [pathlib.Path('README.md')] + sorted(pathlib.Path('docs').glob('*.md'))
for f in files:
    text, fence = [], False
    for line in f.read_text().splitlines():
        if line.startswith('```'): fence = not fence; continue
        if not fence: text.append(re.sub(r'`[^`]*`', '', line))
    for target in re.findall(r'\]\(([^)\s]+)', '\n'.join(text)):
        if re.match(r'[a-z]+://|mailto:', target): continue
        path, _, anchor = target.partition('#')
        dest = (f.parent / path) if path else f
        if not dest.exists():
            print(f'{f}: link to missing {target}'); bad += 1
        elif anchor and dest.suffix == '.md' and anchor not in anchors(dest):
            print(f'{f}: link to missing anchor {target}'); bad += 1
print(f'{len(files)} files checked, {bad} bad links')
sys.exit(1 if bad else 0)
