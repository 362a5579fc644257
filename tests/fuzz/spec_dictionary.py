#!/usr/bin/python3
"""Writes a libFuzzer dictionary for the spec harness from the proto schema:
every field as a JSON key in both spellings protobuf's JSON parser accepts
(proto name and lowerCamelCase) and every enum value as a JSON string, so
the fuzzer reaches resolve_spec through well-formed specs instead of
guessing names byte by byte. Usage: spec_dictionary.py PROTO... > spec.dict
"""
import re
import sys

FIELD = re.compile(r"^\s*(?:optional\s+|repeated\s+)?(?:map<[^>]+>|[\w.]+)\s+(\w+)\s*=\s*\d+\s*;", re.M)
ENUM_VALUE = re.compile(r"^\s*([A-Z][A-Z0-9_]+)\s*=\s*\d+\s*;", re.M)
JSON_TOKENS = ["{", "}", "[", "]", ":", ",", "true", "false", "null", "NaN", "Infinity", "-Infinity",
               "1e308", "-0", "0.5", "1e-9", "4294967296", "\\u0000"]


def camel(name):
    head, *rest = name.split("_")
    return head + "".join(word.capitalize() for word in rest)


def entries(text):
    tokens = set()
    for name in FIELD.findall(text):
        tokens.add(f'"{name}":')
        tokens.add(f'"{camel(name)}":')
    for value in ENUM_VALUE.findall(text):
        tokens.add(f'"{value}"')
    return sorted(tokens)


def quoted(token):
    return '"' + token.replace("\\", "\\\\").replace('"', '\\"') + '"'


def main():
    tokens = []
    for path in sys.argv[1:]:
        with open(path) as proto:
            tokens += entries(proto.read())
    for token in sorted(set(tokens)) + JSON_TOKENS:
        print(quoted(token))


if __name__ == "__main__":
    main()
