"""The figures the README quotes for ``auvopt paper`` are the ones a run gives: energies,
ratios and statuses to the digits printed, and IPOPT's iterations exactly (the solve
times are the machine's and are not compared)."""

from __future__ import annotations

from pathlib import Path

import pytest

from auvopt.scenarios.paper import run_paper

README = Path(__file__).resolve().parents[2] / "README.md"


def _quoted_rows() -> list[list[str]]:
    """The rows of the README's energy table after ``auvopt paper``."""
    lines = README.read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines)
                 if line.startswith("vehicle") and "optimised [J]" in line)
    rows = []
    for line in lines[start + 1:]:
        if line.startswith("```"):
            break
        rows.append(line.split())
    return rows


@pytest.mark.timeout(120)
def test_the_readme_quotes_what_auvopt_paper_prints() -> None:
    quoted = _quoted_rows()
    assert [r[0] for r in quoted] == ["Typhoon", "Remus", "SeaGlider"]
    rows = run_paper().rows
    for q, r in zip(quoted, rows, strict=True):
        vehicle, base, best, ratio, status, iterations = q[:6]
        assert r.vehicle == vehicle
        assert f"{r.baseline_energy:.6g}" == base
        assert f"{r.optimised_energy:.6g}" == best
        assert f"{r.ratio:.4g}" == ratio
        assert r.status == status
        assert r.iterations == int(iterations), (vehicle, r.iterations, iterations)
