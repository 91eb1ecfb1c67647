"""Install Debian packages the project needs, where this machine allows it.

Usage: ``python tools/system_deps.py PACKAGE:COMMAND ...``.  For every pair whose
COMMAND is not on PATH, run ``apt-get install -y PACKAGE`` when we are root and apt
exists; otherwise print a one-line note saying what is missing.  Never fails the
build: the features that need the tool report its absence themselves.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys


def ensure(package: str, command: str) -> None:
    if shutil.which(command):
        return
    if os.name == "posix" and os.geteuid() == 0 and shutil.which("apt-get"):
        print(f"installing Debian package {package} (for `{command}`) ...", flush=True)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.STDOUT}
        code = subprocess.call(["apt-get", "install", "-y", "-q", package], env=env, **quiet)
        if code != 0:
            subprocess.call(["apt-get", "update", "-q"], env=env, **quiet)
            code = subprocess.call(["apt-get", "install", "-y", "-q", package], env=env, **quiet)
        if code == 0 and shutil.which(command):
            return
    print(f"note: `{command}` (Debian package {package}) is not available here; "
          f"features that need it will say so.")


def main(argv: list[str]) -> int:
    for item in argv:
        package, _, command = item.partition(":")
        ensure(package, command or package)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
