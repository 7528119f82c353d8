"""Benchmarks (``scripts/bench <name>``): median and p95, ratios against a peer in the same run."""
