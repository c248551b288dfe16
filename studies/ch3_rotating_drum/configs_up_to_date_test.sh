#!/usr/bin/env bash
# Fails when a checked-in config differs from what make_configs.py writes (edit the script, then
# run it; never edit a generated config by hand).
set -euo pipefail
exec /usr/bin/python3 "$(dirname "$0")/make_configs.py" --check
