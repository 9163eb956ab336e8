"""The report's long tables: a study of many cases is summarised, never printed case by case.

Truths: numpy's min, median and max of the values the table would list, and the balance
verdicts of every case (a summarised table must not hide a failure)."""

import numpy as np
import pandas as pd
import xarray as xr

from elastokin.present.report.tables import TABLE_CASES, _wide_table, breakable
from elastokin.present.report.validation import balance_tables


def _indicators(n_cases):
    rng = np.random.default_rng(4)
    cases = [f"m-{k}" for k in range(n_cases)]
    values = rng.uniform(1.0, 9.0, n_cases)
    rows = pd.DataFrame({"case": cases, "quantity": "equivalent_stress", "statistic": "max",
                         "limb": "1", "value": values * 1e6,
                         "platform.mass": np.linspace(26, 46, n_cases)})
    columns = [("max limb 1", "equivalent_stress", "max", "1", "Pa")]
    table = _wide_table(rows, ["platform.mass"], {"platform.mass": "platform mass (kg)"},
                        columns)
    return values, table


def test_a_table_of_few_cases_lists_every_case():
    values, table = _indicators(TABLE_CASES)
    assert table["summary"] == 0 and len(table["rows"]) == TABLE_CASES
    assert [float(r["cells"][1]) for r in table["rows"]] == [
        float(f"{v:.4g}") for v in values]                      # MPa: the values × 1e-6


def test_a_table_of_many_cases_shows_their_smallest_median_and_largest():
    values, table = _indicators(TABLE_CASES + 11)
    assert table["summary"] == TABLE_CASES + 11
    assert [r["cells"][0] for r in table["rows"]] == ["smallest", "median", "largest"]
    shown = [float(r["cells"][1]) for r in table["rows"]]
    np.testing.assert_allclose(shown, [values.min(), np.median(values), values.max()],
                               rtol=5e-4)
    assert table["head"][-1] == "max limb 1 (MPa)"


def test_a_summarised_balance_table_keeps_the_failures_and_counts_every_case():
    n = TABLE_CASES + 20
    energy = np.full(n, 1e-12)
    equation = np.full(n, 1e-12)
    equation[37] = 1e-6                                        # one failure, deep in the list
    energy[5] = 9e-7                                           # one near its tolerance
    ds = xr.Dataset(
        {"relative_energy_residual": ("case", energy), "max_equation_residual": ("case", equation),
         "equation_tolerance": ("case", np.full(n, 1e-10)),
         "first_step_equation_residual": ("case", np.zeros(n)),
         "time_step": ("case", np.full(n, 2e-4)), "n_steps": ("case", np.full(n, 5000)),
         "energy_verdict": ("case", np.where(energy < 1e-6, "pass", "fail")),
         "equation_verdict": ("case", np.where(equation < 1e-10, "pass", "fail"))},
        coords={"case": [f"c{k}" for k in range(n)]},
        attrs={"energy_tolerance": 1e-6, "equation_tolerance": 1e-10})
    out = balance_tables(ds)
    assert out["shown"] == TABLE_CASES and out["total"] == n
    assert [r["case"] for r in out["rows"][:4]] == ["c37", "c5", "c0", "c1"]   # ties in order
    assert out["counts"] == {"passed": 2 * n - 1, "failed": 1, "checked": 2 * n}


def test_a_case_name_breaks_after_its_separators_only():
    # the name's text is unchanged (a browser or PDF reader drops <wbr>); the breaks fall
    # between its parts, never inside a word or a number
    name = "materials_links-copper__trajectory_duration-0.1__phase--1.5"
    html = str(breakable(name))
    assert html.replace("<wbr>", "") == name
    assert html == ("materials_<wbr>links-<wbr>copper__<wbr>trajectory_<wbr>duration-<wbr>0.1__"
                    "<wbr>phase--<wbr>1.5")
    assert str(breakable("reference")) == "reference"
    assert str(breakable("trailing_")) == "trailing_"


def test_a_case_name_is_escaped():
    assert str(breakable("a<b>&'c_d")) == "a&lt;b&gt;&amp;&#39;c_<wbr>d"


def test_a_template_has_the_breakable_filter(tmp_path):
    from elastokin.present.report.document import render_html

    template = tmp_path / "t.html.j2"
    template.write_text("{% for c in cases %}<td class=\"case\">{{ c | breakable }}</td>"
                        "{% endfor %}")
    assert render_html({"cases": ["a_b", "<x>"]}, template) == (
        '<td class="case">a_<wbr>b</td><td class="case">&lt;x&gt;</td>')
