"""Long work runs in worker processes, model cases in the server's threads."""

import asyncio
import os

import pytest

from jointride.errors import InputError
from jointride.web.params import OptionError
from jointride.web.work import WorkPools, default_processes, json_bytes


def test_long_work_runs_in_another_process():
    pools = WorkPools(1)
    assert asyncio.run(pools.long(os.getpid)) != os.getpid()
    assert asyncio.run(pools.model(os.getpid)) == os.getpid()


def test_no_worker_processes_runs_it_in_threads():
    assert asyncio.run(WorkPools(0).long(os.getpid)) == os.getpid()


def test_a_dead_worker_is_a_503_and_the_next_request_gets_a_new_one():
    pools = WorkPools(2)
    with pytest.raises(OptionError) as err:
        asyncio.run(pools.long(os._exit, 1))
    assert err.value.status == 503 and "\n" not in err.value.message
    assert asyncio.run(pools.long(os.getpid)) != os.getpid()


def test_an_error_in_the_worker_is_raised_with_its_message():
    from jointride.web.api import sweep_document_of

    with pytest.raises(OptionError) as err:
        asyncio.run(WorkPools(1).long(sweep_document_of, [("parameter", "fault"),
                                                          ("values", "2")]))
    assert err.value.field == "values" and err.value.status == 422


def test_worker_count():
    assert [default_processes(n) for n in (1, 2, 3, 16)] == [1, 1, 2, 15]
    with pytest.raises(InputError, match="processes=-1"):
        WorkPools(-1)


def test_json_bytes_is_what_starlette_renders():
    from starlette.responses import JSONResponse

    doc = {"iri_m_per_km": 1.25, "source": "Straße ø.erd", "rows": [None, 2, "a"]}
    assert json_bytes(doc) == JSONResponse(doc).body


def test_workers_run_at_a_lower_priority():
    from jointride.web.work import WORKER_NICE

    mine = os.nice(0)
    assert asyncio.run(WorkPools(1).long(os.nice, 0)) == min(19, mine + WORKER_NICE)
