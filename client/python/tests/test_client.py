"""The pendular Python package against a real daemon: bridges, tables, jobs, results, campaigns."""
import json
import os
import subprocess

import grpc
import pytest

import pendular
from pendular.v1 import experiments_pb2

BRIDGE_KEYS = {"r", "theta_deg", "ustar", "delta1_deg", "delta2_deg", "distance", "volume", "force", "surface",
               "pi_rr", "pi_zz", "energy", "neck_radius", "physical", "method"}
SMALL = {"scene": {"particles": 120, "seed": 2}, "triaxial": {"confining_pa": 20e3, "max_axial_strain": 0.01}}


def cli_json(daemon, *args):
    binary = os.environ.get("PENDULAR")
    if not binary:
        pytest.skip("PENDULAR (the CLI binary) not set: no comparison with the CLI")
    out = subprocess.run([binary, "--server", daemon, "-o", "json", *args], capture_output=True, text=True, timeout=60,
                         check=True).stdout
    return json.loads(out)


def test_bridge_solve_has_the_clis_keys_and_values(client, daemon):
    b = client.bridge_solve(r=1.5, theta_deg=20, ustar=100, delta1_deg=10)
    assert BRIDGE_KEYS <= set(b)
    assert b["force"] > 0 and b["volume"] > 0 and isinstance(b["physical"], bool)
    cli = cli_json(daemon, "bridge", "solve", "--r", "1.5", "--theta", "20", "--ustar", "100", "--delta1", "10")
    assert set(cli) == set(b)
    for k, v in cli.items():
        assert b[k] == pytest.approx(v, rel=1e-12, abs=0) if isinstance(v, float) else b[k] == v, k


def test_bridge_at_and_beyond_rupture(client):
    b = client.bridge_at(r=1, theta_deg=0, ustar=100, distance=0.01)
    assert BRIDGE_KEYS <= set(b) and b["distance"] == pytest.approx(0.01, rel=1e-6)
    far = client.bridge_at(r=1, theta_deg=0, ustar=100, distance=5)
    assert far["exists"] is False and 0 < far["rupture_distance"] < 5


def test_bad_input_names_the_field(client):
    with pytest.raises(pendular.Error) as e:
        client.bridge_solve(r=1, theta_deg=95, ustar=100, delta1_deg=10)
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "theta" in e.value.details
    with pytest.raises(pendular.Error) as e:
        client.submit({"scene": {"particles": 5}, "triaxial": {"confining_pa": 20e3}})
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "scene.particles" in e.value.details
    with pytest.raises(pendular.Error) as e:
        client.submit({"scene": {"particels": 300}})  # a typo in the JSON mapping
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "particels" in e.value.details


def test_table_build_then_cached(client):
    args = dict(theta_deg=20, rmin_m=2e-5, rmax_m=4e-5, suctions_pa=[20e3])
    t = client.table_build(**args)
    assert set(t) == {"id", "nodes", "build_s", "max_rel_err", "cached"}
    assert t["nodes"] > 0 and 0 < t["max_rel_err"] < 1e-3
    again = client.table_build(**args)
    assert again["cached"] is True and again["id"] == t["id"]


def test_submit_watch_results(client):
    job = client.submit(SMALL, idempotency_key="pytest-1")
    assert isinstance(job, str) and job
    assert client.submit(SMALL, idempotency_key="pytest-1") == job
    states = [p["state"] for p in client.watch(job, timeout=600)]
    assert states and states[-1] == "succeeded", states
    r = client.results(job)
    assert set(r) == {"summary", "series"}
    assert r["summary"]["particles"] == 120 and r["summary"]["peak_q_pa"] > 0
    assert len(r["series"]) >= 2
    row = r["series"][-1]
    assert isinstance(row["step"], int) and isinstance(row["menisci"], int)
    assert row["axial_strain"] >= 0.01
    # An ExperimentSpec works as well as a dict.
    spec = experiments_pb2.ExperimentSpec()
    spec.scene.particles = 120
    spec.isotropic.pressure_pa = 10e3
    iso = client.submit(spec)
    assert [p["state"] for p in client.watch(iso, timeout=600)][-1] == "succeeded"
    assert client.status(iso)["kind"] == "isotropic"


def test_results_frame(client):
    pandas = pytest.importorskip("pandas", reason="pandas not installed (Debian: python3-pandas)")
    job = client.submit(SMALL, idempotency_key="pytest-frame")
    list(client.watch(job, timeout=600))
    df = client.results_frame(job)
    assert isinstance(df, pandas.DataFrame)
    assert len(df) == len(client.results(job)["series"]) and "q_pa" in df.columns


def test_campaign_and_summary(client):
    base = {"scene": {"particles": 120, "seed": 1}, "triaxial": {"max_axial_strain": 0.01}}
    campaign, jobs = client.submit_campaign(base, theta_deg=[0], suctions_pa=[0], confining_pa=[10e3, 20e3], seeds=[1])
    assert campaign and len(jobs) == 2
    for j in jobs:
        assert [p["state"] for p in client.watch(j, timeout=600)][-1] == "succeeded"
    s = client.summary(campaign)
    assert s["campaign_id"] == campaign and s["jobs_succeeded"] == 2
    assert len(s["rows"]) == 1 and s["rows"][0]["jobs"] == 2
    assert {p["job_id"] for p in s["points"]} == set(jobs)


def test_vtk_files_and_a_packing_of_ones_own(client, tmp_path):
    # A loose 5 x 5 x 5 lattice, sent as text in the spec (what `pendular submit --packing` does).
    lines = ["# cell 1.5e-3 1.5e-3 1.5e-3"]
    for i in range(125):
        x, y, z = ((n + 0.5) * 3e-4 for n in (i % 5, i // 5 % 5, i // 25))
        lines.append(f"{x:.6e} {y:.6e} {z:.6e} {0.9e-4 + 0.2e-4 * (i % 7) / 6:.6e}")
    spec = {"scene": {"packing": {"content": "\n".join(lines) + "\n", "name": "lattice.xyzr"}},
            "triaxial": {"confining_pa": 20e3, "max_axial_strain": 0.01}, "outputs": {"vtk_interval": 0.005}}
    job = client.submit(spec)
    assert [p["state"] for p in client.watch(job, timeout=600)][-1] == "succeeded"
    assert client.results(job)["summary"]["particles"] == 125
    back = client.status(job)["spec"]["scene"]["packing"]  # the content left out, its size in its place
    assert back["content"] == "" and back["content_bytes"] == len(spec["scene"]["packing"]["content"])
    got = client.vtk_files(job, str(tmp_path / "vtk"))
    names = sorted(os.listdir(tmp_path / "vtk"))
    assert got["files"] == len(names) == 4 * 4 + 4 and got["bytes"] > 0
    assert "particles.pvd" in names and "menisci_0003.vtu" in names
    pvd = (tmp_path / "vtk" / "particles.pvd").read_text()
    assert pvd.count("<DataSet ") == 4 and 'phase="prepared"' in pvd
    with pytest.raises(pendular.Error) as e:
        client.vtk_files(job + "x", str(tmp_path / "no"))
    assert e.value.code == grpc.StatusCode.NOT_FOUND
    bad = dict(spec, scene={"packing": {"content": lines[0] + "\n1e-4 1e-4 1e-4 1e-4\n1.2e-4 1e-4 1e-4 1e-4\n"}})
    with pytest.raises(pendular.Error) as e:
        client.submit(bad)
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT and "scene.packing" in e.value.details
