"""Wrong: never returns (a loop whose stopping rule is never met)."""


def mrp_values(P, R, gamma):
    V = 0.0
    while V >= 0:
        V += 1.0
    return V
