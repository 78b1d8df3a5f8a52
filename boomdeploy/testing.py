"""For a third party's own CI: certify an engine against the reference table in one call.

    from boomdeploy.testing import check_engine

    def test_my_engine_is_certified():
        check_engine(MyEngine())            # or Adapter.from_function(my_deploy), or "mymod:deploy"

``check_engine`` raises AssertionError naming every failing case and quantity (and, for a
result that breaks the result schema, the field); it returns the Certificate when the engine
passes, so a test may look further.  ``out``: also write the report there (docs/engines.md).
"""
from __future__ import annotations


def check_engine(engine, *, cases=None, reference=None, workers: int | None = 1, convergence: int = 0,
                 out=None, plots: bool = False):
    """Certify ``engine`` (an engine object, a function of a Case, or an engine word): the
    Certificate, or an AssertionError with its summary when a case fails.  With ``cases`` (a part
    of the table) it is a partial run: its ``outcome`` is PARTIAL when they pass, not PASSED."""
    from .compare.certify import Outcome, certify
    from .compare.engines import as_engine

    if isinstance(engine, str):
        from .compare import get_engine

        engine = get_engine(engine)
    else:
        engine = as_engine(engine)
    cert = certify(engine, reference=reference, cases=cases, workers=workers, convergence=convergence)
    if out is not None:
        from .compare.certify_report import write_report

        write_report(cert, out, plots=plots)
    if cert.outcome is Outcome.FAILED:       # a passing subset (cases=...) returns, its outcome PARTIAL
        raise AssertionError(cert.summary())
    return cert
