"""The client: one method per daemon call, keyword arguments named as the CLI's JSON fields."""
from __future__ import annotations

import os
import shutil
import zlib
from typing import Any, Dict, Iterable, Iterator, List, Optional, Sequence, Tuple, Union

import grpc
from google.protobuf import json_format
from google.protobuf.descriptor import FieldDescriptor
from google.protobuf.message import Message

from pendular.v1 import bridge_pb2, bridge_pb2_grpc
from pendular.v1 import experiments_pb2, experiments_pb2_grpc
from pendular.v1 import files_pb2, files_pb2_grpc
from pendular.v1 import server_pb2, server_pb2_grpc
from pendular.v1 import tables_pb2, tables_pb2_grpc

# Calls that run long (table builds, result pages) get this; simple calls DEFAULT_TIMEOUT_S.
DEFAULT_TIMEOUT_S = 60.0
LONG_TIMEOUT_S = 3600.0


class Error(Exception):
    """A failed call: `code` is the grpc.StatusCode, `details` the daemon's message."""

    def __init__(self, code: grpc.StatusCode, details: str):
        super().__init__(f"{code.name}: {details}")
        self.code = code
        self.details = details


def to_dict(msg: Message) -> Dict[str, Any]:
    """A message as a dict of Python values, keyed by proto field names (the CLI's JSON keys):
    scalars always (0, "" and False included, as the CLI prints them), optional fields and
    messages only when set, repeated fields as lists, 64-bit integers as int (not strings)."""
    out: Dict[str, Any] = {}
    for f in msg.DESCRIPTOR.fields:
        value = getattr(msg, f.name)
        if f.label == FieldDescriptor.LABEL_REPEATED:
            if f.message_type is not None:
                out[f.name] = [to_dict(v) for v in value]
            else:
                out[f.name] = list(value)
            continue
        if f.has_presence and not msg.HasField(f.name):
            continue
        out[f.name] = to_dict(value) if f.message_type is not None else value
    return out


def _call(fn, request, timeout, metadata):
    try:
        return fn(request, timeout=timeout, metadata=metadata)
    except grpc.RpcError as e:  # the daemon's INVALID_ARGUMENT etc., or UNAVAILABLE
        raise Error(e.code(), e.details()) from None


def _read(path: str) -> bytes:
    with open(path, "rb") as f:
        return f.read()


def _channel(server: str, token: Optional[str], tls_ca: Optional[str], tls_cert: Optional[str],
             tls_key: Optional[str]) -> grpc.Channel:
    """The channel the `pendular` CLI would open (client/rpc.cpp): plaintext without a CA; with one,
    TLS verified against it, the client certificate when given, and the token as call credentials
    (which grpcio attaches only to secure channels). A token without a CA is refused, never sent
    in plaintext."""
    if (tls_cert is None) != (tls_key is None):
        raise ValueError("tls_cert and tls_key go together (pendulard --tls-client-ca asks for both)")
    if not tls_ca:
        if token:
            raise ValueError("a token needs tls_ca (or $PENDULAR_TLS_CA): it is never sent in plaintext")
        if tls_cert:
            raise ValueError("tls_cert needs tls_ca (or $PENDULAR_TLS_CA)")
        return grpc.insecure_channel(server)
    creds = grpc.ssl_channel_credentials(root_certificates=_read(tls_ca),
                                         private_key=_read(tls_key) if tls_key else None,
                                         certificate_chain=_read(tls_cert) if tls_cert else None)
    if token:
        creds = grpc.composite_channel_credentials(creds, grpc.access_token_call_credentials(token))
    return grpc.secure_channel(server, creds)


class Client:
    """A connection to pendulard, set up as the `pendular` CLI's global flags do.

    server: host:port (default $PENDULAR_SERVER, else 127.0.0.1:50051). tls_ca: path of a PEM CA
    certificate (default $PENDULAR_TLS_CA); given, the channel uses TLS and verifies the daemon
    against it, else it is plaintext (a loopback daemon without --tls-cert). token: a bearer token
    of pendulard --tokens (default $PENDULAR_TOKEN), sent as `authorization: Bearer <token>` on
    every call; it needs tls_ca. tls_cert, tls_key: a client certificate and its key (default
    $PENDULAR_TLS_CERT, $PENDULAR_TLS_KEY) for a daemon started with --tls-client-ca.
    Raises ValueError for a token without a CA or a certificate without its key, OSError for a
    file that cannot be read."""

    def __init__(self, server: Optional[str] = None, token: Optional[str] = None, tls_ca: Optional[str] = None,
                 timeout: float = DEFAULT_TIMEOUT_S, tls_cert: Optional[str] = None, tls_key: Optional[str] = None):
        env = os.environ.get
        self.server = server or env("PENDULAR_SERVER") or "127.0.0.1:50051"
        self.timeout = timeout
        self._channel = _channel(self.server, token or env("PENDULAR_TOKEN") or None,
                                 tls_ca or env("PENDULAR_TLS_CA") or None, tls_cert or env("PENDULAR_TLS_CERT") or None,
                                 tls_key or env("PENDULAR_TLS_KEY") or None)
        self._metadata = None  # the token travels as call credentials of the channel
        self._bridge = bridge_pb2_grpc.BridgeServiceStub(self._channel)
        self._tables = tables_pb2_grpc.TableServiceStub(self._channel)
        self._exp = experiments_pb2_grpc.ExperimentServiceStub(self._channel)
        self._server = server_pb2_grpc.ServerServiceStub(self._channel)
        self._files = files_pb2_grpc.ResultFilesServiceStub(self._channel)

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---- server ----
    def info(self) -> Dict[str, Any]:
        """Version, git revision, uptime, data directory, workers (`pendular info`)."""
        return to_dict(_call(self._server.ServerInfo, server_pb2.ServerInfoRequest(), self.timeout, self._metadata))

    # ---- bridges (dimensionless: r = R2/R1 >= 1, u* = u_c R2 / gamma, d* = d / R2) ----
    @staticmethod
    def _conditions(r: float, theta_deg: float, ustar: float) -> bridge_pb2.BridgeConditions:
        c = bridge_pb2.BridgeConditions(theta_deg=theta_deg)
        c.dimensionless.r = r
        c.dimensionless.ustar = ustar
        return c

    def bridge_solve(self, r: float, theta_deg: float, ustar: float, delta1_deg: float,
                     method: str = "") -> Dict[str, Any]:
        """One bridge at filling angle delta1_deg (`pendular bridge solve`): r, theta_deg, ustar,
        delta1_deg, delta2_deg, distance, volume, force, surface, pi_rr, pi_zz, energy,
        neck_radius, physical, method (and stable where known)."""
        req = bridge_pb2.SolveBridgeRequest(conditions=self._conditions(r, theta_deg, ustar), delta1_deg=delta1_deg)
        if method:
            req.solver.method = method
        return to_dict(_call(self._bridge.Solve, req, self.timeout, self._metadata).bridge)

    def bridge_at(self, r: float, theta_deg: float, ustar: float, distance: float) -> Dict[str, Any]:
        """The stable bridge at distance d* (`pendular bridge at`), or
        {"exists": False, "rupture_distance": d*_rupt} beyond rupture."""
        req = bridge_pb2.AtDistanceRequest(conditions=self._conditions(r, theta_deg, ustar), distance=distance)
        resp = _call(self._bridge.AtDistance, req, self.timeout, self._metadata)
        if not resp.exists:
            return {"exists": False, "rupture_distance": resp.rupture_distance}
        return to_dict(resp.bridge)

    # ---- tables ----
    def table_build(self, theta_deg: float, rmin_m: float, rmax_m: float, suctions_pa: Sequence[float],
                    gamma_n_per_m: float = 0.0, rel_accuracy: float = 0.0, blanket: bool = False,
                    timeout: float = LONG_TIMEOUT_S) -> Dict[str, Any]:
        """Builds (or finds cached) the scene bridge table (`pendular table build`): id, nodes,
        build_s, max_rel_err, cached. gamma 0 means 0.073 N/m, rel_accuracy 0 means 1e-4."""
        spec = tables_pb2.TableSpec(theta_deg=theta_deg, rmin_m=rmin_m, rmax_m=rmax_m, suctions_pa=list(suctions_pa),
                                    gamma_n_per_m=gamma_n_per_m, rel_accuracy=rel_accuracy, blanket=blanket)
        try:
            for event in self._tables.BuildTable(tables_pb2.BuildTableRequest(spec=spec), timeout=timeout,
                                                 metadata=self._metadata):
                if event.WhichOneof("event") == "done":
                    return to_dict(event.done)
        except grpc.RpcError as e:
            raise Error(e.code(), e.details()) from None
        raise Error(grpc.StatusCode.UNKNOWN, "the table build ended without a result")

    # ---- experiments ----
    @staticmethod
    def _spec(spec: Union[Dict[str, Any], experiments_pb2.ExperimentSpec]) -> experiments_pb2.ExperimentSpec:
        if isinstance(spec, experiments_pb2.ExperimentSpec):
            return spec
        if not isinstance(spec, dict):
            raise TypeError("spec must be a dict in the ExperimentSpec JSON mapping or an ExperimentSpec")
        try:
            return json_format.ParseDict(spec, experiments_pb2.ExperimentSpec())
        except json_format.ParseError as e:
            raise Error(grpc.StatusCode.INVALID_ARGUMENT, f"spec: {e}") from None

    def submit(self, spec: Union[Dict[str, Any], experiments_pb2.ExperimentSpec], idempotency_key: str = "",
               priority: int = 0) -> str:
        """Queues one experiment; returns its job id. `spec` as in `pendular submit -f spec.json`,
        e.g. {"scene": {"particles": 2000}, "triaxial": {"confining_pa": 20e3}}."""
        req = experiments_pb2.SubmitExperimentRequest(spec=self._spec(spec), idempotency_key=idempotency_key,
                                                      priority=priority)
        return _call(self._exp.SubmitExperiment, req, self.timeout, self._metadata).id

    def submit_campaign(self, base: Union[Dict[str, Any], experiments_pb2.ExperimentSpec],
                        theta_deg: Sequence[float] = (), suctions_pa: Sequence[float] = (),
                        confining_pa: Sequence[float] = (), seeds: Sequence[int] = (), idempotency_key: str = "",
                        priority: int = 0) -> Tuple[str, List[str]]:
        """Queues the theta x suction x confining x seed grid of triaxial tests (suction 0: dry);
        returns (campaign_id, job_ids)."""
        c = experiments_pb2.CampaignSpec(base=self._spec(base), theta_deg=list(theta_deg), suctions_pa=list(suctions_pa),
                                         confining_pa=list(confining_pa), seeds=list(seeds))
        resp = _call(self._exp.SubmitCampaign,
                     experiments_pb2.SubmitCampaignRequest(campaign=c, idempotency_key=idempotency_key,
                                                           priority=priority), self.timeout, self._metadata)
        return resp.campaign_id, list(resp.job_ids)

    def status(self, job_id: str) -> Dict[str, Any]:
        """The job (`pendular status`): id, state, attempts, progress, error, kind, ..., spec."""
        return to_dict(_call(self._exp.GetJob, experiments_pb2.GetJobRequest(id=job_id), self.timeout, self._metadata))

    def jobs(self, state: str = "", campaign_id: str = "") -> List[Dict[str, Any]]:
        """Every job, optionally filtered by state or campaign (all pages)."""
        out, token = [], ""
        while True:
            resp = _call(self._exp.ListJobs, experiments_pb2.ListJobsRequest(state=state, campaign_id=campaign_id,
                                                                             page_size=1000, page_token=token),
                         self.timeout, self._metadata)
            out += [to_dict(j) for j in resp.jobs]
            token = resp.next_page_token
            if not token:
                return out

    def cancel(self, job_id: str) -> Dict[str, Any]:
        return to_dict(_call(self._exp.CancelJob, experiments_pb2.CancelJobRequest(id=job_id), self.timeout,
                             self._metadata))

    def watch(self, job_id: str, timeout: Optional[float] = None) -> Iterator[Dict[str, Any]]:
        """Progress as it happens (`pendular watch`): dicts with id, state, phase, step, fraction,
        strain, p_pa, q_pa, eta_s; the iterator ends when the job ends (the last dict has the
        final state)."""
        try:
            for p in self._exp.WatchJob(experiments_pb2.WatchJobRequest(id=job_id), timeout=timeout,
                                        metadata=self._metadata):
                yield to_dict(p)
        except grpc.RpcError as e:
            raise Error(e.code(), e.details()) from None

    def results(self, job_id: str, page_size: int = 10000) -> Dict[str, Any]:
        """{"summary": {...}, "series": [{...}, ...]} of a succeeded job (`pendular results -o json`),
        every page of the series."""
        summary, series, token = None, [], ""
        while True:
            resp = _call(self._exp.GetResults, experiments_pb2.GetResultsRequest(id=job_id, page_size=page_size,
                                                                                 page_token=token),
                         LONG_TIMEOUT_S, self._metadata)
            if summary is None:
                summary = to_dict(resp.summary)
            series += [to_dict(r) for r in resp.series]
            token = resp.next_page_token
            if not token:
                return {"summary": summary, "series": series}

    def vtk_files(self, job_id: str, directory: str, timeout: float = LONG_TIMEOUT_S) -> Dict[str, Any]:
        """The job's VTK records (spec outputs.vtk_interval) into `directory`, as `pendular results
        ID --vtk DIR`: each file's size and CRC-32 checked against the daemon's manifest as it
        arrives, the files moved into `directory` only when all arrived whole. Returns
        {"vtk_dir", "files", "bytes"}. A missing or damaged file on the daemon's side is
        Error(DATA_LOSS) naming it; one damaged on the way is Error(DATA_LOSS) too."""
        os.makedirs(directory, exist_ok=True)
        partial = os.path.join(directory, f".vtk-partial-{os.getpid()}")
        shutil.rmtree(partial, ignore_errors=True)
        os.mkdir(partial)
        manifest, done, total, out, crc, got = None, 0, 0, None, 0, 0
        try:
            try:
                for chunk in self._files.GetVtkFiles(files_pb2.GetVtkFilesRequest(id=job_id), timeout=timeout,
                                                     metadata=self._metadata):
                    if manifest is None:
                        manifest = list(chunk.manifest)
                        for f in manifest:
                            if not f.name or "/" in f.name or f.name in (".", ".."):
                                raise Error(grpc.StatusCode.DATA_LOSS, f"the manifest names a bad file {f.name!r}")
                        continue
                    i = chunk.file_index
                    if i != done or i >= len(manifest):  # files one after the other, in manifest order
                        raise Error(grpc.StatusCode.DATA_LOSS, f"a chunk of file {i} arrived out of order")
                    f = manifest[i]
                    if out is None:
                        out, crc, got = open(os.path.join(partial, f.name), "wb"), 0, 0
                    if chunk.offset != got:
                        raise Error(grpc.StatusCode.DATA_LOSS, f"VTK file {f.name} arrived out of order")
                    out.write(chunk.data)
                    crc, got = zlib.crc32(chunk.data, crc), got + len(chunk.data)
                    if chunk.last:
                        out.close()
                        out = None
                        if got != f.size or crc != f.crc32:
                            raise Error(grpc.StatusCode.DATA_LOSS,
                                        f"VTK file {f.name} arrived damaged ({got} of {f.size} bytes, CRC-32 {crc}, "
                                        f"the manifest says {f.crc32})")
                        done, total = done + 1, total + got
            except grpc.RpcError as e:
                raise Error(e.code(), e.details()) from None
            if manifest is None or done != len(manifest):
                raise Error(grpc.StatusCode.DATA_LOSS, f"the VTK stream of job {job_id} ended early")
            for f in manifest:
                os.replace(os.path.join(partial, f.name), os.path.join(directory, f.name))
        finally:
            if out is not None:
                out.close()
            shutil.rmtree(partial, ignore_errors=True)
        return {"vtk_dir": directory, "files": done, "bytes": total}

    def results_frame(self, job_id: str):
        """The series as a pandas.DataFrame (one row per record, columns as the series keys)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("results_frame needs pandas (Debian: python3-pandas)") from e
        return pandas.DataFrame(self.results(job_id)["series"])

    def summary(self, campaign_id: str, merge_campaign_ids: Iterable[str] = ()) -> Dict[str, Any]:
        """The campaign's Mohr-Coulomb summary (`pendular summary`): rows by (theta, suction),
        points, dry fit."""
        req = experiments_pb2.GetCampaignSummaryRequest(campaign_id=campaign_id,
                                                        merge_campaign_ids=list(merge_campaign_ids))
        return to_dict(_call(self._exp.GetCampaignSummary, req, LONG_TIMEOUT_S, self._metadata))
