"""`train`'s options are checked by the learners' own parameter constraints; the CLI only names the option."""

import pytest

from soccerdecide.cli import main


@pytest.fixture(scope="module")
def iris(tmp_path_factory):
    path = tmp_path_factory.mktemp("iris") / "iris.csv"
    assert main(["data", "sample", "iris", "-o", str(path)]) == 0
    return path


@pytest.mark.parametrize("argv, message", [
    (["frbcs", "--passes", "-1"], "--passes: FuzzyRuleClassifier: parameter weight_passes must be an int in [0, inf), "
                                  "got -1"),
    (["frbcs", "--rules-per-class", "0"], "--rules-per-class: FuzzyRuleClassifier: parameter rules_per_class must "
                                          "be an int in [1, inf), got 0"),
    (["frbcs", "--min-confidence", "1.5"], "--min-confidence: FuzzyRuleClassifier: parameter min_confidence must be "
                                           "a number in [0, 1], got 1.5"),
    (["c45", "--min-objs", "0"], "--min-objs: C45Classifier: parameter min_objs must be an int in [1, inf), got 0"),
    (["c45", "--cf", "0"], "--cf (given in percent): C45Classifier: parameter cf must be a number in [1e-05, 1], "
                           "got 0.0"),
    (["mlp", "--max-iter", "0"], "--max-iter: MLPBaseline: parameter max_iter must be an int in [1, inf), got 0"),
    (["mlp", "--hidden", "64,0"], "--hidden: MLPBaseline: parameter hidden_layer_sizes must be a non-empty tuple, "
                                  "each item an int in [1, inf), got (64, 0)"),
    (["mlp", "--l2", "-1"], "--l2: MLPBaseline: parameter alpha must be a number in [0, inf), got -1.0"),
])
def test_a_refused_parameter_is_one_line_naming_the_option_and_writes_nothing(iris, tmp_path, capsys, argv, message):
    out = tmp_path / "m.json"
    assert main(["train", argv[0], str(iris), "-o", str(out), *argv[1:]]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: {message}\n"
    assert not out.exists()


def test_a_parameter_scikit_learn_refuses_is_one_line_naming_it() -> None:
    """What MLPClassifier itself refuses (here a solver MLPBaseline does not expose) reads like our own."""
    import numpy as np
    from sklearn.neural_network import MLPClassifier

    from soccerdecide.learn.baselines import MLPBaseline
    from soccerdecide.learn.constraints import InvalidParameterError, from_sklearn

    with pytest.raises(ValueError) as err:
        MLPClassifier(solver="newton").fit(np.zeros((4, 1)), [0, 1, 0, 1])
    mapped = from_sklearn(err.value, MLPBaseline())
    assert isinstance(mapped, InvalidParameterError) and mapped.parameter == "solver"
    assert str(mapped).startswith("MLPBaseline: parameter solver must be a str among ")
    assert str(mapped).endswith(", got 'newton'") and "\n" not in str(mapped)
    assert from_sklearn(ValueError("other"), MLPBaseline()) is None
