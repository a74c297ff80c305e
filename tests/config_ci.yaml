# Overrides of config/config.yaml for the end-to-end test in CI (tests/test_pipeline.py). With the
# fast solvers (shooting on the compiled integrator, the compiled vehicle integrator) the whole
# pipeline takes about a minute, so CI runs it as `make all` does, with nothing reduced.
{}
