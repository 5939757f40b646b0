"""Python client of pendulard (the wet granular DEM service).

    import pendular
    c = pendular.Client("127.0.0.1:50051")
    c.bridge_solve(r=1, theta_deg=20, ustar=100, delta1_deg=10)["force"]

Every answer is a plain dict with the field names of the `pendular` CLI's JSON output (the proto
field names); errors are pendular.Error with the gRPC status code and the daemon's message (which
names the field and its allowed range for bad input)."""
from pendular.client import Client, Error, to_dict

__all__ = ["Client", "Error", "to_dict"]
__version__ = "0.1.0"
