"""Wrong: hands the work to the package (imported inside the function)."""


def mrp_values(P, R, gamma):
    import rlnotes

    return rlnotes.MRP(P, R, gamma).values()
