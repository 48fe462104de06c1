"""drem._options: keyword arguments made from the drem command's key tables, and old key names."""

import re
import subprocess

import pytest

import drem
from drem import _drem
from drem._options import Options, keyword


@pytest.mark.parametrize("model", ["chirp", "pmsm"])
def test_keywords_are_the_command_key_table_by_one_rule(model):
    table = getattr(_drem, model).keys
    options = getattr(drem, model).options
    assert [o.dotted for o in options.options] == [row[0] for row in table]
    for key, _type, _default, _help, alias in table:
        assert options.by_dotted[key].keyword == (alias or key.replace(".", "_"))


def test_timevarying_estimator_keywords_are_its_table():
    keys = [row[0] for row in _drem.timevarying.keys]
    assert "estimator.gamma" in keys and "estimator.prior" in keys
    assert all(drem.timevarying.KEYWORDS[k.split(".")[-1]] == k for k in keys)


def test_pmsm_keywords_follow_the_rule_but_pole_pairs():
    kw = drem.pmsm.options.by_keyword
    assert kw["pole_pairs"].dotted == "motor.pole_pairs"
    assert kw["stage1_gamma"].dotted == "stage1.gamma"
    assert kw["stage2_prior"].dotted == "stage2.prior"


def test_the_table_is_the_one_drem_help_lists(drem_exe):
    out = subprocess.run([str(drem_exe), "estimate", "pmsm", "--help"], capture_output=True,
                         text=True, check=True).stdout
    for key, type_, default, _help, _alias in _drem.pmsm.keys:
        line = next(l for l in out.splitlines() if l.split()[:1] == [key])
        assert re.search(re.escape(type_) + r"\s+" + re.escape(default or "required"), line), line


# A test-only table: "speed" was called "velocity".
TOY = Options.from_table(
    "toy", [("motion.speed", "number", "2.5", "how fast", ""),
            ("motion.count", "integer", "3", "how many", "n")],
    renamed=[("motion.velocity", "motion.speed")])


def test_an_old_name_is_accepted_with_a_deprecation_warning_naming_the_new_one():
    with pytest.warns(DeprecationWarning, match="'motion_velocity' is deprecated: it is now "
                                                "'motion_speed'"):
        assert TOY.resolve(None, {"motion_velocity": 4}) == {"motion_speed": 4.0}
    with pytest.warns(DeprecationWarning, match="'motion.velocity' is deprecated"):
        assert TOY.resolve({"motion": {"velocity": 4}}, {}) == {"motion_speed": 4.0}
    with pytest.warns(DeprecationWarning, match="'motion.velocity' is deprecated"):
        assert TOY.resolve(None, {"motion.velocity": 4}) == {"motion_speed": 4.0}
    assert TOY.resolve(None, {"n": 2}) == {"n": 2}
    assert TOY.dotted({"n": 2, "motion_speed": None}) == {"motion.count": 2}


def test_keyword_rule():
    assert keyword("stage1.gamma") == "stage1_gamma"
    assert keyword("motor.pole_pairs", "pole_pairs") == "pole_pairs"


def test_chirp_theta0_is_the_deprecated_name_of_prior():
    assert ("estimator.theta0", "estimator.prior") in _drem.chirp.renamed
    new = drem.chirp.options.resolve(None, {"n": 3, "prior": [0, 0, 2]})
    with pytest.warns(DeprecationWarning, match="'theta0' is deprecated: it is now 'prior'"):
        assert drem.chirp.options.resolve(None, {"n": 3, "theta0": [0, 0, 2]}) == new
    with pytest.warns(DeprecationWarning, match="'estimator.theta0' is deprecated: it is now "
                                                "'estimator.prior'"):
        old = drem.chirp.options.resolve({"signal": {"n": 3}, "estimator": {"theta0": [0, 0, 2]}},
                                         {})
    assert old == new


def test_timevarying_theta0_is_the_deprecated_name_of_prior():
    assert ("estimator.theta0", "estimator.prior") in _drem.timevarying.renamed
    assert drem.timevarying.KEYWORDS["prior"] == "estimator.prior"
    assert "theta0" not in drem.timevarying.KEYWORDS

