"""tools/mutation.py: the report `make mutate` writes from mutmut's results."""

import pytest

from tools import mutation

OUTCOMES = {
    "rlnotes.dp.x_f__mutmut_1": "killed",
    "rlnotes.dp.x_f__mutmut_2": "timeout",
    "rlnotes.dp.x_f__mutmut_3": "survived",
    "rlnotes.dp.x_f__mutmut_4": "survived",
    "rlnotes.dp.xǁMDPǁg__mutmut_1": "no tests",
    "rlnotes.dp.xǁMDPǁg__mutmut_2": "not checked",
    "rlnotes.chains.x_h__mutmut_1": "killed",
    "rlnotes.chains.x_h__mutmut_2": "segfault",
}
EQUIV = {"rlnotes.dp.x_f__mutmut_4": "same floats", "rlnotes.chains.x_h__mutmut_1": "?"}


def test_report_counts_each_outcome_and_leaves_equivalents_out_of_the_score():
    text = mutation.render(OUTCOMES, EQUIV, ["dp", "chains", "td"])
    rows = {line.split(" | ")[0][2:]: line for line in text.splitlines() if "|" in line}
    # mutants, killed, timeout, survived, no tests, equivalent, not checked, score
    assert rows["dp"] == "| dp | 6 | 1 | 1 | 1 | 1 | 1 | 1 | 50.0% |"
    assert rows["chains"] == "| chains | 2 | 1 | 0 | 0 | 0 | 0 | 0 | 50.0% |"
    assert rows["td"] == "| td | 0 | 0 | 0 | 0 | 0 | 0 | 0 | - |"
    assert rows["**all**"].endswith(" | 8 | 2 | 1 | 1 | 1 | 1 | 1 | 50.0% |")
    assert "Other outcomes (counted as not killed): segfault" in text
    survivors = text.split("## Survivors (2)")[1].split("##")[0]
    assert "`rlnotes.dp.x_f__mutmut_3` (survived)" in survivors
    assert "`rlnotes.dp.xǁMDPǁg__mutmut_1` (no tests)" in survivors
    assert "mutmut_4" not in survivors
    # a listed mutant that a test kills is stale
    assert "`rlnotes.chains.x_h__mutmut_1`: killed, not survived" in text


def test_equivalent_list_names_mutants_of_the_configured_modules_with_reasons():
    equiv = mutation.equivalent()
    assert len(equiv) >= 85  # 92 less 6 of td's and _episodes' removed code
    assert {mutation.module_of(n) for n in equiv} <= set(mutation.modules())
    assert all(n.rpartition("__mutmut_")[2].isdigit() for n in equiv)
    assert all(": " in reason for reason in equiv.values())  # "change: reason"


def test_an_equivalent_entry_without_a_reason_is_refused(tmp_path):
    path = tmp_path / "equiv.txt"
    path.write_text("# header\nrlnotes.dp.x_f__mutmut_1\n", encoding="utf-8")
    with pytest.raises(ValueError, match="no '  # reason'"):
        mutation.equivalent(path)


def test_unknown_module_is_refused(capsys):
    with pytest.raises(SystemExit):
        mutation.main(["report", "--modules", "mdp.dp,nosuch"])
    assert "unknown ['nosuch']" in capsys.readouterr().err
