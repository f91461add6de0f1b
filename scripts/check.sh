#!/usr/bin/env bash
# Exactly what CI runs: a green run here is a green CI run.
set -euo pipefail
exec bash "$(dirname "$0")/../.ci/run"
