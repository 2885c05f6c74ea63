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
#: The calculator's workbook takes seconds a request (openpyxl): fewer examples of it.
SLOW = "/api/joint/workbook"
#: Seconds a generated request may take (the workbook: up to 10 s on a loaded machine). [s]
TIMEOUT = 120


@schema.exclude(path=SLOW).parametrize()
@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
def test_no_server_error(case):
    check_case(case)


@schema.include(path=SLOW).parametrize()
@settings(max_examples=3, deadline=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
def test_no_server_error_slow(case):
    check_case(case)


def check_case(case):
    response = case.call_and_validate(checks=[not_a_server_error], timeout=TIMEOUT)
    if 400 <= response.status_code < 500 and "json" in response.headers.get(
            "content-type", ""):
        detail = response.json().get("detail")
        if isinstance(detail, str):
            assert "\n" not in detail  # one line, as the command line prints it
