#!/usr/bin/python3
"""The Forrestal (1994) band of DESIGN §8.1 from the command line.

The formula lives in the client package (client/python/crater/forrestal.py), where campaigns and
`crater.results.load_campaign` use it; this file keeps the benchmark's command and imports.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "client", "python"))
from crater.forrestal import *  # noqa: E402,F401,F403
from crater.forrestal import __doc__ as _doc, main  # noqa: E402,F401

if __name__ == "__main__":
    main()
