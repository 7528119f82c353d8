"""
Accuracy of a learned self-collision model against the analytic labels.

The acceptance bar of the shipped jointNERF (issue 4), on held-out
configurations: mean absolute error under MAX_MEAN_ABS_ERROR; of the
configurations penetrating more than PENETRATING, at least MIN_RECALL flagged
(predicted d > 0); of those clear by more than CLEAR, under MAX_FALSE_POSITIVE
flagged.
"""

import numpy as np

PENETRATING = 0.01  # m
CLEAR = 0.02  # m
MAX_MEAN_ABS_ERROR = 0.005  # m
MIN_RECALL = 0.995
MAX_FALSE_POSITIVE = 0.01
# Seed of the held-out set (the shipped-weights test; the training report): a
# training run must use another seed.
HELD_OUT_SEED = 20_240_611
HELD_OUT_SIZE = 100_000


def accuracy(predicted: np.ndarray, labels: np.ndarray) -> dict:
    """Return the metrics of predicted vs analytic penetration (N,) m, as plain floats/ints."""
    predicted = np.asarray(predicted, np.float64)
    labels = np.asarray(labels, np.float64)
    error = np.abs(predicted - labels)
    penetrating = labels > PENETRATING
    clear = labels < -CLEAR
    flagged = predicted > 0.0
    return {
        'count': int(len(labels)),
        'mean_abs_error_m': float(error.mean()),
        'p99_abs_error_m': float(np.percentile(error, 99)),
        'max_abs_error_m': float(error.max()),
        'penetrating_count': int(penetrating.sum()),
        'recall_penetrating': float(flagged[penetrating].mean()) if penetrating.any() else 1.0,
        'clear_count': int(clear.sum()),
        'false_positive_clear': float(flagged[clear].mean()) if clear.any() else 0.0,
    }
