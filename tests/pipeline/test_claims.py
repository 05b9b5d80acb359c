"""The paper's claims as checks (``adaptive_inverse.pipeline.claims``): an asserted claim that the
results
do not bear out stops the build naming it; a generated one is worded by the results; every claim
lands in the ledger with its numbers."""

import pandas as pd
import pytest

from adaptive_inverse.pipeline.claims import LEDGER_ENV, ClaimFailed, Claims, evidence_text
from adaptive_inverse.pipeline.paper import PaperBuildError, execute_notebook


def test_an_asserted_claim_prints_its_text_when_it_holds():
    claims = Claims()
    assert claims.check("faster", 7.2 < 8.0, "LPF + reset is faster", mean=7.2) == (
        "LPF + reset is faster"
    )
    (made,) = claims.made
    assert (made.claim, made.kind, made.holds, made.evidence) == (
        "faster",
        "asserted",
        True,
        "mean=7.2",
    )


def test_an_asserted_claim_that_does_not_hold_stops_with_its_name_and_numbers():
    claims = Claims()
    with pytest.raises(ClaimFailed) as err:
        claims.check("faster", 9.1 < 8.0, "LPF + reset is faster", mean=(8.0, 9.1))
    text = str(err.value)
    assert "'faster'" in text and "mean=8 -> 9.1" in text and "LPF + reset is faster" in text
    assert claims.made[0].holds is False  # recorded before it stops


def test_a_generated_claim_takes_the_wording_the_results_choose():
    claims = Claims()
    up = claims.either("direction", 9.1 > 8.0, "degrades", "improves", d=1.1)
    down = claims.either("direction 2", 7.1 > 8.0, "degrades", "improves", d=-0.9)
    assert (up, down) == ("degrades", "improves")
    assert [c.kind for c in claims.made] == ["generated", "generated"]
    assert [c.holds for c in claims.made] == [True, False]


def test_a_claim_name_is_made_once():
    claims = Claims()
    claims.either("x", True, "a", "b")
    with pytest.raises(ValueError, match="'x' is made twice"):
        claims.check("x", True, "a")


def test_evidence_prints_numbers_to_six_digits_and_pairs_as_a_change():
    assert evidence_text({"a": 1.23456789, "b": "x", "c": (1, 2.5)}) == "a=1.23457; b=x; c=1 -> 2.5"


def test_the_ledger_is_written_where_the_build_asks(tmp_path, monkeypatch):
    claims = Claims()
    claims.either("one", True, "a", "b", v=1)
    claims.check("two", True, "c", v=2)
    monkeypatch.delenv(LEDGER_ENV, raising=False)
    assert claims.write() is None  # by hand, no ledger
    monkeypatch.setenv(LEDGER_ENV, str(tmp_path / "claims.csv"))
    path = claims.write()
    table = pd.read_csv(path)
    assert list(table.columns) == ["claim", "kind", "holds", "printed", "evidence"]
    assert table.claim.tolist() == ["one", "two"]
    assert table.kind.tolist() == ["generated", "asserted"]


NOTEBOOK = """```python
from adaptive_inverse.pipeline.claims import Claims

claims = Claims()
print(claims.check("the_mean_falls", {holds}, "the mean falls", mean=(10.6, 8.1)))
claims.write()
```
"""


def test_a_failing_claim_fails_the_notebook_build_naming_it(tmp_path):
    source = tmp_path / "nb.md"
    source.write_text(NOTEBOOK.format(holds="False"))
    with pytest.raises(PaperBuildError, match="the_mean_falls.*mean=10.6 -> 8.1"):
        execute_notebook(source, tmp_path, claims_out=tmp_path / "claims.csv")


def test_a_holding_claim_builds_and_lands_in_the_ledger(tmp_path):
    source = tmp_path / "nb.md"
    source.write_text(NOTEBOOK.format(holds="True"))
    execute_notebook(source, tmp_path, claims_out=tmp_path / "claims.csv")
    table = pd.read_csv(tmp_path / "claims.csv")
    assert table.claim.tolist() == ["the_mean_falls"] and table.holds.all()
