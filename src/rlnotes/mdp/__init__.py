"""The tabular core: chains, MRPs and MDPs, policies, returns, dynamic programming."""
