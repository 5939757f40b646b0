"""A real pendulard on a free loopback port in a temporary data directory, for the whole session.
PENDULARD names the daemon binary (and PENDULAR the CLI, for the comparisons)."""
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def daemon(tmp_path_factory):
    binary = os.environ.get("PENDULARD")
    if not binary:
        pytest.fail("set PENDULARD to the pendulard binary (ctest python_package does)")
    data = tmp_path_factory.mktemp("data")
    proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--data-dir", str(data), "--workers", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = proc.stdout.readline()
    if not line.startswith("listening on "):
        proc.kill()
        pytest.fail(f"pendulard did not start: {line!r}")
    yield line.split()[-1]
    proc.terminate()
    proc.wait(timeout=30)


@pytest.fixture()
def client(daemon):
    import pendular

    with pendular.Client(daemon) as c:
        yield c
