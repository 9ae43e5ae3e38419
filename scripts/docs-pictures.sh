#!/bin/sh
# Redraw the pictures of docs/model-format.md with `pelea draw` (tests/test_draw.py checks they are current).
set -eu
cd "$(dirname "$0")/.."
pelea=${PELEA:-.venv/bin/pelea}
$pelea draw rehabilitation -o docs/images/rehabilitation.svg
$pelea draw rehabilitation --panel flow -o docs/images/rehabilitation-flow.svg
$pelea draw rehabilitation --panel patient-left -o docs/images/rehabilitation-patient-left.svg
$pelea draw blocks-game --panel flow -o docs/images/blocks-game-flow.svg
$pelea draw group-quiz --panel flow -o docs/images/group-quiz-flow.svg
