"""Experiments of scripts/evaluate: the paper's tables and figures reproduced in simulation."""
