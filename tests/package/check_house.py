#!/usr/bin/env python3
"""The house rules of docs/architecture.md, checked on the sources:
  - no .c file over 600 lines in tools/, over 500 in lib/ (its subfolders included);
  - no function over 120 lines in tools/ or lib/;
  - each program folder of tools/ holds 12 files or fewer;
  - no include cycle among the headers of tools/ or of lib/;
  - no call cycle among the files of tools/ or of lib/: a.c calls a function b.c defines and b.c,
    directly or through others, calls one a.c defines.
usage: check_house.py REPO_ROOT   (exit 1 and one line per breach)"""
import os, re, sys
root = sys.argv[1] if len(sys.argv) > 1 else '.'
LIMITS = {'tools': 600, 'lib': 500}
PROGRAMS = ['rbfrender', 'rbfrender_mpi', 'rbfbench', 'rbfview', 'rbfload']
MAX_FUNCTION = 120
breaches = []

def sources(top, exts):
    for d, _, fs in os.walk(os.path.join(root, top)):
        for f in sorted(fs):
            if f.endswith(exts):
                yield os.path.relpath(os.path.join(d, f), root)

def strip(text):
    """Comments, strings and character literals blanked, newlines kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('/*', i):
            j = text.find('*/', i + 2); j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j])); i = j
        elif text.startswith('//', i):
            j = text.find('\n', i); j = n if j < 0 else j
            out.append(' ' * (j - i)); i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + re.sub(r'[^\n]', ' ', text[i + 1:j]) + c); i = j + 1
        elif c == '#':  # a preprocessor line (with continuations) holds no braces we count
            j = i
            while True:
                k = text.find('\n', j); k = n if k < 0 else k
                if k > 0 and text[k - 1] == '\\' and k < n: j = k + 1; continue
                break
            out.append(re.sub(r'[^\n]', ' ', text[i:k])); i = k
        else:
            out.append(c); i += 1
    return ''.join(out)

def functions(path):
    """(name, first line, line count) of every function body at file scope."""
    text = strip(open(os.path.join(root, path), errors='replace').read())
    depth, result = 0, []
    start = None
    for m in re.finditer(r'[{}]', text):
        if m.group() == '{':
            if depth == 0:
                before = text[:m.start()].rstrip()
                if before.endswith(')'):
                    # the name before the parameter list's opening parenthesis
                    k, level = len(before) - 1, 0
                    while k >= 0:
                        if before[k] == ')': level += 1
                        elif before[k] == '(':
                            level -= 1
                            if level == 0: break
                        k -= 1
                    name = re.search(r'([A-Za-z_]\w*)\s*$', before[:k])
                    start = (name.group(1) if name else '?', text.count('\n', 0, m.start()) + 1)
                else:
                    start = None
            depth += 1
        else:
            depth -= 1
            if depth == 0 and start:
                end = text.count('\n', 0, m.start()) + 1
                result.append((start[0], start[1], end - start[1] + 1))
                start = None
    return result

for top, limit in LIMITS.items():
    for path in sources(top, ('.c', '.cpp')):
        lines = open(os.path.join(root, path), errors='replace').read().count('\n')
        if lines > limit:
            breaches.append('%s: %d lines (at most %d in %s/)' % (path, lines, limit, top))
        for name, line, count in functions(path):
            if count > MAX_FUNCTION:
                breaches.append('%s:%d: %s is %d lines (at most %d)' % (path, line, name, count, MAX_FUNCTION))

for program in PROGRAMS:
    folder = os.path.join(root, 'tools', program)
    if os.path.isdir(folder):
        n = len([f for f in os.listdir(folder) if os.path.isfile(os.path.join(folder, f))])
        if n > 12:
            breaches.append('tools/%s/: %d files (at most 12)' % (program, n))

def include_graph(top):
    nodes = {}
    for path in sources(top, ('.c', '.h', '.cpp')):
        stem = path
        text = open(os.path.join(root, path), errors='replace').read()
        for inc in re.findall(r'^\s*#\s*include\s+"([^"]+)"', text, re.M):
            # resolve against the including file's folder, then every folder of top
            cands = [os.path.normpath(os.path.join(os.path.dirname(path), inc))]
            cands += [os.path.normpath(os.path.join(d, inc)) for d in {os.path.dirname(p) for p in sources(top, ('.h',))}]
            for c in cands:
                if os.path.isfile(os.path.join(root, c)):
                    other = c
                    if other != stem:
                        nodes.setdefault(stem, set()).add(other)
                    break
    return nodes

for top in LIMITS:
    graph = include_graph(top)
    colour, stack, cycles = {}, [], set()
    def visit(v):
        colour[v] = 1; stack.append(v)
        for w in sorted(graph.get(v, ())):
            if colour.get(w) == 1:
                cyc = stack[stack.index(w):]
                k = cyc.index(min(cyc)); cycles.add(tuple(cyc[k:] + cyc[:k]))
            elif not colour.get(w):
                visit(w)
        stack.pop(); colour[v] = 2
    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if not colour.get(v): visit(v)
    for c in sorted(cycles):
        breaches.append('include cycle: ' + ' -> '.join(c + (c[0],)))

def call_graph(top):
    """file -> the files whose (non-static) functions it calls."""
    texts = {p: strip(open(os.path.join(root, p), errors='replace').read())
             for p in sources(top, ('.c', '.cpp'))}
    defined = {}
    for path, text in texts.items():
        for name, _, _ in functions(path):
            # a definition at file scope not marked static
            m = re.search(r'(^|\n)([^\n;{}]*\b%s\s*\()' % re.escape(name), text)
            if m and not re.match(r'\s*(static|inline)\b', m.group(2)):
                defined.setdefault(name, path)
    deps = {}
    for path, text in texts.items():
        for name in set(re.findall(r'\b([A-Za-z_]\w*)\s*\(', text)):
            owner = defined.get(name)
            if owner and owner != path:
                deps.setdefault(path, set()).add(owner)
    return deps

def cycles_of(graph):
    colour, stack, cycles = {}, [], set()
    def visit(v):
        colour[v] = 1; stack.append(v)
        for w in sorted(graph.get(v, ())):
            if colour.get(w) == 1:
                cyc = stack[stack.index(w):]
                k = cyc.index(min(cyc)); cycles.add(tuple(cyc[k:] + cyc[:k]))
            elif not colour.get(w):
                visit(w)
        stack.pop(); colour[v] = 2
    for v in sorted(graph):
        if not colour.get(v): visit(v)
    return sorted(cycles)

for top in LIMITS:
    for c in cycles_of(call_graph(top)):
        breaches.append('call cycle: ' + ' -> '.join(c + (c[0],)))

for b in breaches:
    print(b)
print('house rules: %d breach(es)' % len(breaches))
sys.exit(1 if breaches else 0)
