"""Parameter studies: many independent contact cases, stored crash-safe, run locally or on Dask.

    from tcontact.sweep import load_study, run_study
    study = load_study("study.toml")
    report = run_study(study, "out/study")              # local process pool
    report = run_study(study, "out/study", executor="dask", scheduler="tcp://host:8786")

A study expands into :class:`Case` objects (frozen, hashed by their inputs); the pure
function :func:`run_case` solves one and returns its rows (railway units) and pressure
fields; :class:`StudyStore` keeps each finished case in the study folder with atomic
writes, so a rerun of the same study computes only the missing cases. See docs/sweeps.md.
"""

from ..casework.cases import Case, CaseResult, GridSpec, run_case, run_cases, solve_case
from .comparison import compare_rows, main_patch_rows
from .execute import StudyReport, chunk_cases, run_study
from .paper import PAPER_TABLE_1, paper_study, run_paper_study, table_1
from .store import COLUMN_NAMES, StudyStore
from .study import Study, load_study, study_from_mapping

__all__ = [
    "COLUMN_NAMES",
    "PAPER_TABLE_1",
    "Case",
    "CaseResult",
    "GridSpec",
    "Study",
    "StudyReport",
    "StudyStore",
    "chunk_cases",
    "compare_rows",
    "load_study",
    "main_patch_rows",
    "paper_study",
    "run_case",
    "run_cases",
    "run_paper_study",
    "run_study",
    "solve_case",
    "study_from_mapping",
    "table_1",
]
