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
# libFuzzer's own, allocation, and the C and C++ runtime libraries (glibc's
# frames are named by their source: string/../sysdeps/..., csu/...). In the
# harness binary, crater's frames carry a source file and line; a bare
# "(fuzz_<name>+0x...)" frame is the sanitizer runtime, e.g. its strdup.
RUNTIME = re.compile(r"__interceptor_|__asan|__sanitizer|__ubsan|__lsan|fuzzer::|compiler-rt|libclang_rt|"
                     r"\bmalloc\b|\bcalloc\b|\brealloc\b|\bfree\b|operator new|operator delete|"
                     r"libc\.so|libstdc\+\+|libm\.so|sysdeps/|csu/|\(\S*fuzz_\w+\+0x[0-9a-f]+\)")
FRAME = re.compile(r"^\s*#(\d+) 0x[0-9a-f]+ (?:in )?(.*)$")


def frames_after(lines, start):
    frames = []
    for line in lines[start + 1:]:
        match = FRAME.match(line)
        if match:
            frames.append(match.group(2))
        elif frames:
            break
    return frames


def owner(frames):
    """The library a stack's first frame of interest is in, or None for crater's."""
    frame = next((f for f in frames if not RUNTIME.search(f)), "")
    return next((name for name in LIBRARIES if name in frame), None), frame


def main():
    with open(sys.argv[1], errors="replace") as log:
        lines = log.read().splitlines()
    start = next((i for i, line in enumerate(lines)
                  if re.search(r"ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:", line)), None)
    if start is None:
        print("crater: no sanitizer report found (the fuzzer exited with an error)")
        return 1
    headline = lines[start].strip()
    library, frame = owner(frames_after(lines, start))
    # A library writing past a buffer crater allocated is crater's misuse of
    # it (the buffer handed to it was too small); one reading past its own
    # buffer may land in any neighbour, crater's included.
    writes = any(line.startswith("WRITE of size") for line in lines[start:start + 3])
    allocated = next((i for i in range(start, len(lines)) if "allocated by thread" in lines[i]), None)
    if library and writes and allocated is not None and owner(frames_after(lines, allocated))[0] is None:
        print(f"crater: {headline} in a buffer crater allocated, at {frame}")
        return 1
    if library:
        print(f"library {library}: {headline} at {frame}")
        return 0
    print(f"crater: {headline} at {frame or '(no frame)'}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
