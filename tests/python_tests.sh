#!/usr/bin/env bash
# The Python package's tests (ctest's Python.pytest): pytest on python/tests with the package
# installed in the virtual environment VENV (scripts/test.sh makes it and installs the package),
# compared with the command-line program RAYMARCH. Exit 77 (skipped) where VENV has no pytest.
# Usage: python_tests.sh VENV RAYMARCH   (in the source directory)
set -euo pipefail
venv=$1 cli=$2
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pytest" 2>/dev/null; then
  echo "skipped: no virtual environment with pytest in $venv (bash scripts/test.sh makes it)"
  exit 77
fi
RAYMARCH_CLI=$cli exec "$venv/bin/python" -m pytest -q python/tests
