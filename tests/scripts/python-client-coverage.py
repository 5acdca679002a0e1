#!/usr/bin/python3
"""Every operation of the OpenAPI document has a method of shoal_client.Client named by its
operationId; fails naming those that do not. The document is read from a private `shoal
serve`. Usage: python-client-coverage.py path/to/shoal mission.json"""
import inspect
import sys

import shoal_client

shoal, mission = sys.argv[1], sys.argv[2]
with shoal_client.Server(mission, shoal=shoal) as client:
    document = client.get_openapi()

operations = []
for path, item in document["paths"].items():
    for method, op in item.items():
        if method == "parameters":
            continue
        if "operationId" not in op:
            sys.exit(f"python-client-coverage: {method.upper()} {path} has no operationId")
        operations.append((op["operationId"], method.upper(), path))

missing = [o for o in operations
           if not callable(getattr(shoal_client.Client, o[0], None))
           or not inspect.isfunction(getattr(shoal_client.Client, o[0]))]
for op, method, path in missing:
    print(f"FAIL: no method Client.{op} for {method} {path}")
print(f"python-client-coverage: {len(operations)} operations, {len(operations) - len(missing)} "
      f"with a method")
sys.exit(1 if missing or not operations else 0)
