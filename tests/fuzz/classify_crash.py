#!/usr/bin/python3
"""Says whose code a libFuzzer crash report is in, from the first frame of
its first stack that is not the sanitizer's or libFuzzer's own: crater's
(exit 1) or an uninstrumented Debian library's that crater cannot fix, such
as libhdf5 reading a corrupted file (exit 0). Prints one line either way.
Usage: classify_crash.py FUZZER_LOG
"""
import re
import sys

LIBRARIES = ("libhdf5", "libprotobuf", "libabsl")
# Frames passed over to reach the code that did it: the sanitizers' and
# libFuzzer's own, allocation, and the C and C++ runtime libraries.
RUNTIME = re.compile(r"__interceptor_|__asan|__sanitizer|__ubsan|__lsan|fuzzer::|compiler-rt|libclang_rt|"
                     r"\bmalloc\b|\bcalloc\b|\brealloc\b|\bfree\b|operator new|operator delete|"
                     r"libc\.so|libstdc\+\+|libm\.so")
FRAME = re.compile(r"^\s*#(\d+) 0x[0-9a-f]+ (?:in )?(.*)$")


def first_stack(lines):
    start = next((i for i, line in enumerate(lines)
                  if re.search(r"ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:", line)), None)
    if start is None:
        return None, []
    frames = []
    for line in lines[start + 1:]:
        match = FRAME.match(line)
        if match:
            frames.append(match.group(2))
        elif frames:
            break
    return lines[start].strip(), frames


def main():
    with open(sys.argv[1], errors="replace") as log:
        lines = log.read().splitlines()
    headline, frames = first_stack(lines)
    if headline is None:
        print("crater: no sanitizer report found (the fuzzer exited with an error)")
        return 1
    frame = next((f for f in frames if not RUNTIME.search(f)), "")
    library = next((name for name in LIBRARIES if name in frame), None)
    if library:
        print(f"library {library}: {headline} at {frame}")
        return 0
    print(f"crater: {headline} at {frame or '(no frame)'}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
