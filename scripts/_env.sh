# Sourced by scripts/asymdyn and scripts/test: make (once) the virtual environment
# .venv beside the checkout with asymdyn and its test tools, then set $venv.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$here/.venv"
pick_python() {
  for py in "${PYTHON:-}" python3 python3.13 python3.12 python3.11; do
    [ -n "$py" ] && command -v "$py" >/dev/null 2>&1 || continue
    if "$py" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
      echo "$py"; return 0
    fi
  done
  echo "asymdyn needs Python >= 3.11 (set PYTHON=/path/to/python3.11)" >&2
  return 1
}
if [ ! -x "$venv/bin/asymdyn" ] || [ "$here/pyproject.toml" -nt "$venv/.installed" ]; then
  py="$(pick_python)"
  echo "setting up $venv (once) ..." >&2
  "$py" -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --upgrade pip >&2
  "$venv/bin/python" -m pip install --quiet -e "$here[test]" >&2
  touch "$venv/.installed"
fi
