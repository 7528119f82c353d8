"""STORM's cost terms (paper Eq 1-7), each batched over rollouts x steps, returning (K, H)."""
