"""A secure channel to pendulard for Python clients: TLS verified against a CA file and a bearer
token, from arguments or from PENDULAR_TLS_CA / PENDULAR_TOKEN, the same as the `pendular` CLI.
Small on purpose, so the Python package can take it over as it is."""
import os

import grpc


def secure_channel(address, tls_ca=None, token=None, tls_cert=None, tls_key=None):
    """grpc.Channel to `address`; with neither a CA nor a token (nor their variables) a plaintext
    channel, as to a loopback daemon without --tokens. A token without a CA is refused: it would
    travel in plaintext."""
    tls_ca = tls_ca or os.environ.get("PENDULAR_TLS_CA")
    token = token or os.environ.get("PENDULAR_TOKEN")
    tls_cert = tls_cert or os.environ.get("PENDULAR_TLS_CERT")
    tls_key = tls_key or os.environ.get("PENDULAR_TLS_KEY")
    if not tls_ca:
        if token:
            raise ValueError("a token needs a TLS CA (tls_ca or PENDULAR_TLS_CA): it is never sent in plaintext")
        return grpc.insecure_channel(address)

    def read(path):
        with open(path, "rb") as f:
            return f.read()

    creds = grpc.ssl_channel_credentials(root_certificates=read(tls_ca),
                                         private_key=read(tls_key) if tls_key else None,
                                         certificate_chain=read(tls_cert) if tls_cert else None)
    if token:
        creds = grpc.composite_channel_credentials(creds, grpc.access_token_call_credentials(token))
    return grpc.secure_channel(address, creds)
