#!/usr/bin/env bash
# `make test-slurm`: start a single-node SLURM on 127.0.0.1 (tools/slurm/cluster.sh), run the SLURM
# tests and the sweep benchmark through it, and stop every daemon it started, pass or fail.
set -euo pipefail
cd "$(dirname "$0")/../.."
CLUSTER=tools/slurm/cluster.sh
BIN=.venv/bin

bash "$CLUSTER" install
# A cluster left by an earlier run that was killed goes first (its daemons, its /etc/slurm link).
bash "$CLUSTER" stop
trap 'bash "$CLUSTER" stop' EXIT
timeout 180 bash "$CLUSTER" start
eval "$(bash "$CLUSTER" env)"
timeout 900 "$BIN/python" -m pytest -m slurm tests/test_slurm.py
# Throughput locally (1 and 2 cores) and through SLURM, and the overhead per chunk (printed only).
timeout 900 "$BIN/hydromount" sweep bench tests/data/sweep_small.yaml --slurm
