"""The API against its own OpenAPI schema (schemathesis): no generated request gets a 500.

Bounded: a few examples per operation, so the run takes about a minute; the property is
the server's (every malformed request is a 4xx with one line), not the schema's detail.
"""

import pytest

schemathesis = pytest.importorskip("schemathesis")

from hypothesis import HealthCheck, settings  # noqa: E402
from schemathesis.checks import not_a_server_error  # noqa: E402

from jointride.web.api import create_app  # noqa: E402

schema = schemathesis.openapi.from_asgi("/openapi.json", create_app())


@pytest.fixture()
def quick_workbook(monkeypatch):
    """The calculator's workbook (``GET /api/joint/workbook``) as an empty book: writing the
    real one takes seconds of openpyxl per valid case, hundreds of them here. Its options
    are still parsed and checked as the CLI's; the book itself is tested in
    test_web_reports.py (cell for cell the CLI's)."""
    from openpyxl import Workbook

    import jointride.export.joint_workbook as jw

    monkeypatch.setattr(jw, "joint_workbook", lambda geometry, **kwargs: Workbook())


@schema.parametrize()
@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
def test_no_server_error(case, quick_workbook):
    response = case.call_and_validate(checks=[not_a_server_error])
    if 400 <= response.status_code < 500 and "json" in response.headers.get(
            "content-type", ""):
        detail = response.json().get("detail")
        if isinstance(detail, str):
            assert "\n" not in detail  # one line, as the command line prints it
