"""`sweep(..., client=)` on a dask.distributed LocalCluster of two worker processes: the rows are
those of the local sweep (and so of `screwkit sweep --format json`), but for their times."""

import pytest

import screwkit as sk

distributed = pytest.importorskip("distributed")


def without_times(rows):
    return [{k: v for k, v in r.items() if k not in ("time_s", "solve_s")} for r in rows]


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_rows_on_workers_are_the_local_rows(client):
    vary = {"a": "0.03..0.05:3", "c": [0.09, 0.5]}
    local = sk.sweep("graphs/four-bar.toml", vary=vary, task="mobility")
    remote = sk.sweep("graphs/four-bar.toml", vary=vary, task="mobility", client=client)
    assert len(remote) == 6
    assert without_times(remote) == without_times(local)
    assert any(r["status"] != "ok" for r in remote)
    # The cluster is the two worker processes the rows were spread over.
    assert len(client.scheduler_info()["workers"]) == 2


def test_a_bad_sweep_is_refused_before_anything_is_sent(client):
    with pytest.raises(sk.GraphError):
        sk.sweep("graphs/four-bar.toml", vary={"nope": [1]}, client=client)


def test_tolerance_on_workers_is_the_local_document(client):
    args = ("graphs/four-bar.toml", {"a": "0.1 mm", "d": "0.2 mm"})
    local = sk.tolerance(*args, set={"O2": "90 deg"}, samples=500, seed=3)
    remote = sk.tolerance(*args, set={"O2": "90 deg"}, samples=500, seed=3, client=client,
                          block=64)
    assert remote == local
    assert remote["monte_carlo"]["samples"] == 500
