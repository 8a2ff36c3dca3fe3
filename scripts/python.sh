#!/usr/bin/env bash
# Prints the Python interpreter that sees Debian's python3-matplotlib (the system one), even when
# another python3 (pyenv, a virtualenv) comes first on PATH.
for p in /usr/bin/python3 python3; do
  if "$p" -c "import matplotlib" 2>/dev/null; then echo "$p"; exit 0; fi
done
echo "python3 with matplotlib not found: run 'bash scripts/setup.sh'" >&2
exit 1
