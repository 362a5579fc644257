"""The gRPC client of craterd (crater.v1.CraterService)."""
from __future__ import annotations

import hashlib
import os
import time
from pathlib import Path
from typing import Iterator, Mapping

import grpc
from google.protobuf import json_format

from crater.v1 import job_pb2, service_pb2, service_pb2_grpc

#: The history names of DESIGN §5, in the order of the HistorySample message.
HISTORY_NAMES = tuple(
    field.name for field in service_pb2.HistorySample.DESCRIPTOR.fields if field.name != "index"
)
TERMINAL_STATES = ("SUCCEEDED", "FAILED", "CANCELLED")


class CraterError(Exception):
    """A call the daemon refused; `code` is the gRPC status name."""

    def __init__(self, code: str, message: str):
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message


class SpecError(CraterError, ValueError):
    """The spec was refused (INVALID_ARGUMENT); `field` names the bad field."""

    def __init__(self, code: str, message: str, field: str = ""):
        super().__init__(code, message)
        self.field = field


class NotFoundError(CraterError, KeyError):
    """No job with that id (NOT_FOUND)."""

    __str__ = Exception.__str__


class QueueFullError(CraterError):
    """The daemon's queue is full (RESOURCE_EXHAUSTED); try again later."""


class AuthenticationError(CraterError):
    """Missing or wrong bearer token (UNAUTHENTICATED)."""


class NotReadyError(CraterError):
    """The job has no result yet (FAILED_PRECONDITION)."""


_ERRORS = {
    grpc.StatusCode.NOT_FOUND: NotFoundError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: QueueFullError,
    grpc.StatusCode.UNAUTHENTICATED: AuthenticationError,
    grpc.StatusCode.FAILED_PRECONDITION: NotReadyError,
}


def _error(rpc_error: grpc.RpcError) -> CraterError:
    code = rpc_error.code()
    message = rpc_error.details() or ""
    if code == grpc.StatusCode.INVALID_ARGUMENT:
        trailing = dict(rpc_error.trailing_metadata() or ())
        field = trailing.get("crater-field", message.split(":", 1)[0])
        return SpecError(code.name, message, field)
    return _ERRORS.get(code, CraterError)(code.name, message)


def _to_dict(message) -> dict:
    return json_format.MessageToDict(
        message, preserving_proto_field_name=True, including_default_value_fields=True
    )


def sample_dict(sample: service_pb2.HistorySample) -> dict:
    """A HistorySample as a dict keyed by the DESIGN §5 history names."""
    return {name: getattr(sample, name) for name in HISTORY_NAMES}


def to_spec(spec) -> job_pb2.JobSpec:
    """A JobSpec from a JobSpec, a dict in the proto JSON form, or JSON text."""
    if isinstance(spec, job_pb2.JobSpec):
        return spec
    try:
        if isinstance(spec, Mapping):
            return json_format.ParseDict(spec, job_pb2.JobSpec())
        if isinstance(spec, (str, bytes)):
            return json_format.Parse(spec, job_pb2.JobSpec())
    except json_format.ParseError as error:
        raise SpecError("INVALID_ARGUMENT", f"spec: {error}", "spec") from None
    raise TypeError(f"spec must be a dict, JSON text or a JobSpec, not {type(spec).__name__}")


class Client:
    """A connection to craterd.

    address: host:port (default 127.0.0.1:50051, or $CRATER_SERVER).
    token: the daemon's bearer token, if it was started with --auth-token-file.
    root_certificates: PEM bytes (or a path) of the CA to trust: TLS on.
    """

    def __init__(
        self,
        address: str | None = None,
        token: str | None = None,
        *,
        root_certificates: bytes | str | os.PathLike | None = None,
        timeout: float = 60.0,
    ):
        self.address = address or os.environ.get("CRATER_SERVER", "127.0.0.1:50051")
        if root_certificates is not None:
            if not isinstance(root_certificates, bytes):
                root_certificates = Path(root_certificates).read_bytes()
            credentials = grpc.ssl_channel_credentials(root_certificates)
            self._channel = grpc.secure_channel(self.address, credentials)
        else:
            self._channel = grpc.insecure_channel(self.address)
        self._stub = service_pb2_grpc.CraterServiceStub(self._channel)
        self._metadata = (("authorization", f"Bearer {token}"),) if token else ()
        self.timeout = timeout

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _call(self, method, request, timeout=None):
        try:
            return method(request, metadata=self._metadata, timeout=timeout or self.timeout)
        except grpc.RpcError as error:
            raise _error(error) from None

    # --- jobs -------------------------------------------------------------
    def submit(self, spec) -> str:
        """Queues a spec (dict in proto JSON form, JSON text or JobSpec); returns the job id."""
        return self._call(self._stub.SubmitJob, to_spec(spec)).id

    def job(self, job_id: str) -> dict:
        """The job as a dict (proto field names): state, progress, last_sample, ..."""
        return _to_dict(self.get(job_id))

    def get(self, job_id: str) -> service_pb2.Job:
        return self._call(self._stub.GetJob, service_pb2.GetJobRequest(id=job_id))

    def state(self, job_id: str) -> str:
        return service_pb2.JobState.Name(self.get(job_id).state)

    def jobs(self, state: str | None = None, labels: Mapping[str, str] | None = None) -> list[dict]:
        """Every job in submission order, optionally of one state and with these labels."""
        request = service_pb2.ListJobsRequest(
            state=service_pb2.JobState.Value(state) if state else 0,
            labels=dict(labels or {}),
            page_size=1000,
        )
        jobs = []
        while True:
            response = self._call(self._stub.ListJobs, request)
            jobs.extend(_to_dict(job) for job in response.jobs)
            if not response.next_page_token:
                return jobs
            request.page_token = response.next_page_token

    def cancel(self, job_id: str) -> str:
        """Cancels a job; returns its state right after (RUNNING until it stops)."""
        job = self._call(self._stub.CancelJob, service_pb2.CancelJobRequest(id=job_id))
        return service_pb2.JobState.Name(job.state)

    # --- streams ----------------------------------------------------------
    def events(self, job_id: str, start_index: int = 0, timeout: float | None = None):
        """The raw ProgressEvent stream of WatchJob."""
        request = service_pb2.WatchJobRequest(id=job_id, start_index=start_index)
        stream = self._stub.WatchJob(request, metadata=self._metadata, timeout=timeout)
        try:
            yield from stream
        except grpc.RpcError as error:
            raise _error(error) from None
        finally:
            stream.cancel()

    def watch(self, job_id: str, start_index: int = 0, reconnect_timeout: float = 60.0) -> Iterator[dict]:
        """Every history sample of the job (recorded so far, then live) as a
        dict keyed by the DESIGN §5 names; ends when the job ends. The final
        state is then in `self.last_state` and its message in `self.last_message`.
        If the daemon goes away (a restart, a crash), it is asked again for up
        to `reconnect_timeout` seconds and the watch goes on from the next
        sample: no gap, no duplicate."""
        self.last_state = None
        self.last_message = ""
        next_index = start_index
        unavailable_since = None
        while True:
            request = service_pb2.WatchJobRequest(id=job_id, start_index=next_index)
            stream = self._stub.WatchJob(request, metadata=self._metadata)
            try:
                for event in stream:
                    unavailable_since = None
                    kind = event.WhichOneof("event")
                    if kind == "sample":
                        next_index = event.sample.index + 1
                        yield sample_dict(event.sample)
                    elif kind == "state":
                        name = service_pb2.JobState.Name(event.state.state)
                        if name in TERMINAL_STATES:
                            self.last_state = name
                            self.last_message = event.state.message
                            return
                return
            except grpc.RpcError as error:
                # A daemon going down ends the stream UNAVAILABLE, or CANCELLED
                # for a call that reaches it while it shuts down.
                if error.code() not in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED):
                    raise _error(error) from None
                unavailable_since = unavailable_since or time.monotonic()
                if time.monotonic() - unavailable_since > reconnect_timeout:
                    raise _error(error) from None
            finally:
                stream.cancel()
            time.sleep(0.2)  # the daemon is restarting: ask again

    def wait(self, job_id: str, timeout: float | None = None) -> str:
        """Blocks until the job ends; returns "SUCCEEDED", "FAILED" or "CANCELLED".
        Raises TimeoutError after `timeout` seconds. Survives a daemon restart."""
        deadline = None if timeout is None else time.monotonic() + timeout
        huge = 2**63  # skip the samples: only the state matters here
        while True:
            remaining = None if deadline is None else max(0.0, deadline - time.monotonic())
            request = service_pb2.WatchJobRequest(id=job_id, start_index=huge)
            try:
                for event in self._stub.WatchJob(request, metadata=self._metadata, timeout=remaining):
                    if event.WhichOneof("event") == "job":
                        state = service_pb2.JobState.Name(event.job.state)
                    elif event.WhichOneof("event") == "state":
                        state = service_pb2.JobState.Name(event.state.state)
                    else:
                        continue
                    if state in TERMINAL_STATES:
                        return state
            except grpc.RpcError as error:
                if error.code() == grpc.StatusCode.DEADLINE_EXCEEDED:
                    raise TimeoutError(f"job {job_id} still running after {timeout} s") from None
                if error.code() != grpc.StatusCode.UNAVAILABLE:
                    raise _error(error) from None
            if deadline is not None and time.monotonic() >= deadline:
                raise TimeoutError(f"job {job_id} still running after {timeout} s")
            time.sleep(0.2)  # the daemon is restarting: ask again

    def fetch(self, job_id: str, path: str | os.PathLike) -> str | os.PathLike:
        """Downloads the HDF5 result to `path` (atomically; the size and SHA-256
        are checked before the file appears), writes the XDMF beside it; returns `path`."""
        target = Path(path)
        partial = target.with_name(target.name + ".part")
        digest = hashlib.sha256()
        total, expected, written = None, "", 0
        stream = self._stub.FetchResult(
            service_pb2.FetchResultRequest(id=job_id), metadata=self._metadata, timeout=self.timeout * 10
        )
        try:
            with open(partial, "wb") as file:
                for chunk in stream:
                    total, expected = chunk.total_size, chunk.sha256
                    if chunk.offset != written:
                        raise CraterError("DATA_LOSS", f"chunk at {chunk.offset}, expected {written}")
                    file.write(chunk.data)
                    digest.update(chunk.data)
                    written += len(chunk.data)
            if total is None or written != total:
                raise CraterError("DATA_LOSS", f"received {written} of {total} bytes")
            if digest.hexdigest() != expected:
                raise CraterError("DATA_LOSS", "SHA-256 of the received file does not match")
            os.replace(partial, target)
        except grpc.RpcError as error:
            raise _error(error) from None
        finally:
            if partial.exists():
                partial.unlink()
        from .xdmf import write_xdmf_beside

        write_xdmf_beside(target)  # DESIGN §5: ParaView opens what a fetch leaves
        return path
