#!/usr/bin/env python3
"""Fails when a function in the given C++ files is longer than LIMIT lines (CONTRIBUTING: a run() wires
named parts; no function in the tree over 80 lines).

A function is a definition whose header ends its line with '{' at the indentation of its enclosing scope
(clang-formatted code: scripts/lint checks that first); its length runs from that line to its closing brace.
Lambdas and nested blocks count towards the function that holds them.

    scripts/function_size.py [--limit N] FILE...
"""
import re
import sys

HEADER = re.compile(r'^\s*[A-Za-z_][^;]*\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->[^{]*)?\{\s*$')
NOT_A_FUNCTION = re.compile(r'^\s*(namespace|struct|class|enum|union|if|for|while|switch|do|else|catch|try)\b')


def strip(line):
    line = re.sub(r'"([^"\\]|\\.)*"', '""', line)
    line = re.sub(r"'([^'\\]|\\.)*'", "''", line)
    return re.sub(r'//.*', '', line)


def long_functions(path, limit):
    depth = 0
    start = None
    start_depth = 0
    name = ''
    found = []
    with open(path, encoding='utf-8') as f:
        lines = f.read().split('\n')
    for number, raw in enumerate(lines, 1):
        code = strip(raw)
        if start is None and HEADER.match(code) and not NOT_A_FUNCTION.match(code) and '=' not in code.split('(')[0]:
            start, start_depth, name = number, depth, code.strip()
        depth += code.count('{') - code.count('}')
        if start is not None and depth == start_depth:
            length = number - start + 1
            if length > limit:
                found.append((path, start, length, name))
            start = None
    return found


def main(argv):
    limit = 80
    if len(argv) > 1 and argv[0] == '--limit':
        limit = int(argv[1])
        argv = argv[2:]
    found = []
    for path in argv:
        found += long_functions(path, limit)
    for path, line, length, name in found:
        print(f'{path}:{line}: {length} lines, more than {limit}: {name}', file=sys.stderr)
    return 1 if found else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
