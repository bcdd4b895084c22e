"""Wrong: returns text, not numbers."""


def mrp_values(P, R, gamma):
    return "V = R + gamma P V"
