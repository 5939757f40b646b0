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


ALICE_TOKEN, BOB_TOKEN = "alice-pytest-token-0123456789", "bob-pytest-token-0123456789"


@pytest.fixture(scope="session")
def tls_daemon(tmp_path_factory):
    """A pendulard serving TLS (a throwaway CA and server certificate made with openssl) that wants
    bearer tokens: alice and bob, both users. Yields (address, CA path)."""
    binary = os.environ.get("PENDULARD")
    if not binary:
        pytest.fail("set PENDULARD to the pendulard binary (ctest python_package does)")
    work = tmp_path_factory.mktemp("tls")
    ssl = ("set -e; openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=ca -keyout ca.key -out ca.pem; "
           "openssl req -newkey rsa:2048 -nodes -subj /CN=localhost -keyout s.key -out s.csr; "
           "printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\\n' > san; "
           "openssl x509 -req -in s.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 1 -extfile san -out s.pem")
    subprocess.run(["sh", "-c", ssl], cwd=work, check=True, capture_output=True)
    tokens = work / "tokens"
    tokens.write_text(f"{ALICE_TOKEN} alice user\n{BOB_TOKEN} bob user\n")
    os.chmod(tokens, 0o600)
    proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--data-dir", str(work / "data"), "--workers", "1",
                             "--tls-cert", str(work / "s.pem"), "--tls-key", str(work / "s.key"),
                             "--tokens", str(tokens)],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = proc.stdout.readline()
    if not line.startswith("listening on "):
        proc.kill()
        pytest.fail(f"pendulard (TLS) did not start: {line!r}")
    yield line.split()[-1], str(work / "ca.pem")
    proc.terminate()
    proc.wait(timeout=30)
