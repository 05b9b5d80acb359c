"""The catalogue of figures and tables (``adaptive_inverse.config.catalogue``): every item
named once, numbered from its stem, its caption filled from the config, and the paper's
captions carry the catalogue's numbers."""

import re
import string
from pathlib import Path

import pytest

from adaptive_inverse.config import catalogue
from adaptive_inverse.config.defaults import defaults

ROOT = Path(__file__).resolve().parents[2]


def _fields(template):
    return [f for _, f, _, _ in string.Formatter().parse(template) if f]


def test_every_item_is_named_once_and_numbered_from_its_stem():
    stems = [f.stem for f in catalogue.FIGURES]
    assert len(stems) == len(set(stems)) == len(catalogue.FIGURE)
    assert len(catalogue.TABLES) == len(catalogue.TABLE) >= 19
    for f in catalogue.FIGURES:
        assert re.fullmatch(r"fig(\d\d|S\d+)_\w+", f.stem), f.stem
        assert f.title and f.category in (catalogue.PAPER_FIGURES, catalogue.OTHER_FIGURES)
        if f.caption:
            assert f.caption.startswith(f.number), f.stem
        if f.kind in catalogue.SEEK_KINDS:
            assert f.variant, f.stem
    for t in catalogue.TABLES:
        assert t.label.startswith("Table ") and len(t.caption) > 20, t.stem


@pytest.mark.parametrize(
    "stem, plain, padded",
    [
        ("fig04_settling_nonadaptive", "Fig. 4", "Fig. \u20074"),
        ("fig13_settling_adaptive_lpf_reset", "Fig. 13", "Fig. 13"),
        ("figS2_settling_adaptive_baseline", "Fig. S2", "Fig. S\u20072"),
        ("figS10_loop_suite", "Fig. S10", "Fig. S10"),
    ],
)
def test_the_number_comes_from_the_stem(stem, plain, padded):
    assert catalogue.figure_number(stem) == plain
    assert catalogue.figure_number(stem, pad=True) == padded


def test_every_caption_is_filled_from_the_config_and_follows_it():
    config = defaults()
    for f in catalogue.FIGURES:
        filled = f.caption_for(config)
        assert "{" not in filled, f.stem
        for field in _fields(f.caption):
            section, key = re.fullmatch(r"(\w+)\[(\w+)\]", field).groups()
            changed = {**config, section: {**config[section], key: 777}}
            assert "777" in f.caption_for(changed), (f.stem, field)


def test_only_the_seek_figures_of_the_variants_run_are_made():
    few = catalogue.seek_figures(["nonadaptive"])
    assert set(few) == {"fig04_settling_nonadaptive", "fig05_trajectories_nonadaptive"}
    every = ["nonadaptive", "adaptive_baseline", "adaptive_lpf", "adaptive_lpf_reset"]
    assert len(catalogue.seek_figures(every)) == 11


def test_the_papers_captions_carry_the_catalogues_numbers():
    """paper.md's ``figure(stem, caption)`` refuses a caption without its number; every
    catalogued figure the paper shows starts with the catalogue's number."""
    source = (ROOT / "paper" / "paper.md").read_text()
    shown = re.findall(r'figure\(\s*(?:f?)"(fig\w+)",\s*f?"(Fig\. [S\d]+)', source)
    assert len(shown) >= 15
    for stem, number in shown:
        assert catalogue.FIGURE[stem].number == number, stem
