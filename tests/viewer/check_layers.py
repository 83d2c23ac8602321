#!/usr/bin/env python3
"""rbfview's files call each other in one direction only (tools/rbfview.h says
which file sits above which): a file that names a function another of the given
files defines depends on it, and these dependencies must not close a circle.

usage: check_layers.py FILE.c...   (exit 0: no circle; 1: the circle is printed)
"""
import re
import sys

DEF = re.compile(r'^[A-Za-z_][\w \t\*]*?\b([A-Za-z_]\w*)\s*\([^;]*$')  # at column 0, no ';'
COMMENT = re.compile(r'/\*.*?\*/|//[^\n]*', re.S)
STRING = re.compile(r'"(?:\\.|[^"\\])*"')


def read(path):
    text = COMMENT.sub(' ', open(path, encoding='utf-8', errors='replace').read())
    return STRING.sub('""', text)


def main(paths):
    defined = {}  # function -> the file that defines it (not static)
    texts = {p: read(p) for p in paths}
    for path, text in texts.items():
        for line in text.split('\n'):
            m = DEF.match(line)
            if m and not line.startswith(('static', 'typedef', 'struct', 'enum')):
                defined[m.group(1)] = path
    deps = {p: set() for p in paths}
    for path, text in texts.items():
        for name in set(re.findall(r'\b([A-Za-z_]\w*)\s*\(', text)):
            owner = defined.get(name)
            if owner and owner != path:
                deps[path].add(owner)
    # depth-first search for a circle
    state, stack = {}, []

    def visit(p):
        state[p] = 1
        stack.append(p)
        for q in sorted(deps[p]):
            if state.get(q) == 1:
                return stack[stack.index(q):] + [q]
            if q not in state:
                found = visit(q)
                if found:
                    return found
        state[p] = 2
        stack.pop()
        return None

    for p in sorted(paths):
        if p not in state:
            circle = visit(p)
            if circle:
                print('call circle: ' + ' -> '.join(circle))
                return 1
    for p in sorted(paths):
        print('%s -> %s' % (p, ', '.join(sorted(deps[p])) or '-'))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]) if len(sys.argv) > 1 else 2)
