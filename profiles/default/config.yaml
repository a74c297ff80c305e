# Workstation profile. Snakemake reads profiles/default/ by itself when no --profile is given, so
# `make all` and a plain `snakemake` use it; `--cores N` on the command line overrides.
cores: all
# A job killed mid-way (Ctrl-C, a crash) leaves no output (every rule writes atomically); rerun the
# same command and only what is missing is computed again.
rerun-incomplete: true
printshellcmds: false
show-failed-logs: true
