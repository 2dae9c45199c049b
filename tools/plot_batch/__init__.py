"""tools/plot-batch: figures (the paper's Figs. 12-17 and the simulation's metrics) and a
report from a batch's results.db (batch/README.md)."""
