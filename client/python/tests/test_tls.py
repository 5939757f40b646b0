"""Client(server, token=..., tls_ca=...) against a real pendulard serving TLS with bearer tokens:
the token and the CA are used (the daemon answers and records the token's user as the owner), a
missing or wrong token is UNAUTHENTICATED, another user's job is PERMISSION_DENIED, a plaintext
client gets no answer, and a token is never sent without TLS."""
import grpc
import pytest

import pendular
from conftest import ALICE_TOKEN, BOB_TOKEN

SMALL = {"scene": {"particles": 120, "seed": 3}, "triaxial": {"confining_pa": 20e3, "max_axial_strain": 0.01}}


@pytest.fixture(autouse=True)
def no_environment(monkeypatch):
    for v in ("PENDULAR_TOKEN", "PENDULAR_TLS_CA", "PENDULAR_TLS_CERT", "PENDULAR_TLS_KEY"):
        monkeypatch.delenv(v, raising=False)


def test_token_and_ca_are_used(tls_daemon):
    address, ca = tls_daemon
    with pendular.Client(address, token=ALICE_TOKEN, tls_ca=ca) as c:
        assert c.info()["version"]
        job = c.submit(SMALL)
        assert c.status(job)["owner"] == "alice"
    with pendular.Client(address, token=BOB_TOKEN, tls_ca=ca) as c:
        with pytest.raises(pendular.Error) as e:
            c.status(job)
        assert e.value.code == grpc.StatusCode.PERMISSION_DENIED
        assert all(j["owner"] == "bob" for j in c.jobs())


def test_the_environment_is_read_like_the_clis(tls_daemon, monkeypatch):
    address, ca = tls_daemon
    monkeypatch.setenv("PENDULAR_TLS_CA", ca)
    monkeypatch.setenv("PENDULAR_TOKEN", ALICE_TOKEN)
    with pendular.Client(address) as c:
        assert c.info()["version"]


@pytest.mark.parametrize("token", [None, "wrong-token-0123456789abcdef"])
def test_no_or_a_wrong_token_is_unauthenticated(tls_daemon, token):
    address, ca = tls_daemon
    with pendular.Client(address, token=token, tls_ca=ca, timeout=10) as c:
        with pytest.raises(pendular.Error) as e:
            c.info()
        assert e.value.code == grpc.StatusCode.UNAUTHENTICATED


def test_plaintext_to_a_tls_daemon_gets_no_answer(tls_daemon):
    address, _ = tls_daemon
    with pendular.Client(address, timeout=5) as c:
        with pytest.raises(pendular.Error) as e:
            c.info()
        assert e.value.code == grpc.StatusCode.UNAVAILABLE


def test_a_token_without_tls_is_refused(tls_daemon):
    address, _ = tls_daemon
    with pytest.raises(ValueError, match="tls_ca"):
        pendular.Client(address, token=ALICE_TOKEN)
    with pytest.raises(ValueError, match="go together"):
        pendular.Client(address, tls_ca="ca.pem", tls_cert="c.pem")
