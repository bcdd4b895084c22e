"""Self-contained games with their own dynamics: the k-armed testbed and blackjack."""
