"""The one Markdown table helper every report and summary uses."""

import pytest

from soccerdecide.experiments import markdown as md


def test_a_table_is_header_rule_and_rows_with_the_reports_spacing():
    assert md.table(["Method", "Accuracy (%)", "Goal"], [["FRBCS", 72.5, "**met**"], ["C4.5", "", "-"]], "lrc") == [
        "| Method | Accuracy (%) | Goal |", "|---|---:|:---:|", "| FRBCS | 72.5 | **met** |", "| C4.5 |  | - |"]
    assert md.table(["a"], [], "l") == ["| a |", "|---|"]


def test_bad_alignments_are_one_clear_error():
    with pytest.raises(ValueError, match=r"^2 columns but 3 alignment letters \('lrr'\)$"):
        md.table(["a", "b"], [], "lrr")
    with pytest.raises(ValueError, match="alignment 'lx': use l, r or c per column"):
        md.rule("lx")
