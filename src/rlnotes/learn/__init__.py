"""Learning from experience: agents, the loop, MC, TD, traces, planning, FA."""
