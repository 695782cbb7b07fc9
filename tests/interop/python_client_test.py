"""A client in another language: Debian's python3-grpcio calls both servers.

Stubs are generated at test time from the project's protos with protoc and
grpc_python_plugin, the servers are started on free loopback ports, and the test checks
health, a good call and bad calls with their documented status codes. A second planner
serves TLS with bearer tokens (a CA made with openssl at test time): a call with the
token works, one without is UNAUTHENTICATED, another principal's session is
PERMISSION_DENIED.

usage: /usr/bin/python3 python_client_test.py PLANNER_BIN SIM_BIN PROTO_DIR GRPC_PROTO_DIR PY_PLUGIN
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time


def generate_stubs(out_dir, proto_dir, grpc_proto_dir, plugin):
    protos = [os.path.join("save", "v1", name) for name in ("common.proto", "planner.proto", "simulator.proto")]
    # The health proto's own path (grpc/health/v1) would shadow the installed grpc
    # package, so it is compiled from a copy under another directory; its package, and so
    # the service name on the wire, stays grpc.health.v1.
    health_dir = os.path.join(out_dir, "protos", "health_stub")
    os.makedirs(health_dir)
    shutil.copy(os.path.join(grpc_proto_dir, "grpc", "health", "v1", "health.proto"), health_dir)
    subprocess.run(["protoc", "-I", proto_dir, "-I", os.path.join(out_dir, "protos"), "--python_out", out_dir,
                    "--grpc_python_out", out_dir, "--plugin=protoc-gen-grpc_python=" + plugin]
                   + protos + ["health_stub/health.proto"], check=True)


def make_pki(work_dir):
    """A CA, a server certificate for 127.0.0.1 and a token file; returns their paths."""
    pki = os.path.join(work_dir, "pki")
    os.makedirs(pki)
    with open(os.path.join(pki, "server.ext"), "w") as f:
        f.write("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    for command in (
            "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=py-ca -keyout ca.key -out ca.pem",
            "openssl req -newkey rsa:2048 -nodes -subj /CN=localhost -keyout server.key -out server.csr",
            "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 "
            "-extfile server.ext -out server.pem"):
        subprocess.run(command.split(), cwd=pki, check=True, capture_output=True)
    with open(os.path.join(pki, "tokens.yaml"), "w") as f:
        f.write("tokens:\n  - principal: py-robot\n    token: %s\n  - principal: other\n    token: %s\n"
                % (TOKEN, OTHER_TOKEN))
    return pki


TOKEN = "python-interop-token-0123456789"
OTHER_TOKEN = "another-principal-token-987654"


def start_server(binary, work_dir, name, extra=()):
    port_file = os.path.join(work_dir, name + ".port")
    log = open(os.path.join(work_dir, name + ".log"), "w")
    process = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--port-file", port_file] + list(extra),
                               stdout=log, stderr=subprocess.STDOUT)
    deadline = time.time() + 30
    while time.time() < deadline:
        if process.poll() is not None:
            raise RuntimeError(name + " exited early with " + str(process.returncode))
        if os.path.exists(port_file):
            with open(port_file) as f:
                text = f.read().strip()
            if text:
                return process, "127.0.0.1:" + text
        time.sleep(0.02)
    process.kill()
    raise RuntimeError(name + " did not report its port")


def main():
    planner_bin, sim_bin, proto_dir, grpc_proto_dir, plugin = sys.argv[1:6]
    work_dir = tempfile.mkdtemp(prefix="save_interop_")
    generate_stubs(work_dir, proto_dir, grpc_proto_dir, plugin)
    sys.path.insert(0, work_dir)
    import grpc
    from health_stub import health_pb2, health_pb2_grpc
    from save.v1 import planner_pb2, planner_pb2_grpc, simulator_pb2, simulator_pb2_grpc

    planner, planner_address = start_server(planner_bin, work_dir, "planner")
    sim, sim_address = start_server(sim_bin, work_dir, "sim")
    pki = make_pki(work_dir)
    secure, secure_address = start_server(
        planner_bin, work_dir, "secure_planner",
        ["--tls-cert", os.path.join(pki, "server.pem"), "--tls-key", os.path.join(pki, "server.key"),
         "--tokens", os.path.join(pki, "tokens.yaml")])
    passed, failed = 0, 0

    def check(name, condition, detail=""):
        nonlocal passed, failed
        if condition:
            passed += 1
            print("ok   " + name)
        else:
            failed += 1
            print("FAIL " + name + " " + str(detail))

    def code_of(call, request):
        try:
            call(request, timeout=10)
            return grpc.StatusCode.OK, ""
        except grpc.RpcError as error:
            return error.code(), error.details()

    try:
        planner_channel = grpc.insecure_channel(planner_address)
        sim_channel = grpc.insecure_channel(sim_address)
        for label, channel, service in (("planner", planner_channel, "save.v1.Planner"),
                                        ("sim", sim_channel, "save.v1.Simulator")):
            health = health_pb2_grpc.HealthStub(channel)
            for name in ("", service):
                answer = health.Check(health_pb2.HealthCheckRequest(service=name), timeout=10)
                check("%s health %r SERVING" % (label, name),
                      answer.status == health_pb2.HealthCheckResponse.SERVING, answer)

        stub = planner_pb2_grpc.PlannerStub(planner_channel)
        created = stub.CreateSession(planner_pb2.CreateSessionRequest(session_id="py-robot"), timeout=10)
        check("CreateSession fills the defaults", created.resolution_m == 0.05 and created.camera.width_px == 640,
              created)
        code, details = code_of(stub.CreateSession, planner_pb2.CreateSessionRequest(resolution_m=math.nan))
        check("NaN resolution is INVALID_ARGUMENT naming the field",
              code == grpc.StatusCode.INVALID_ARGUMENT and "resolution_m" in details, (code, details))
        code, details = code_of(stub.GetSessionStats, planner_pb2.GetSessionStatsRequest(session_id="nobody"))
        check("unknown session is NOT_FOUND", code == grpc.StatusCode.NOT_FOUND, (code, details))
        stats = stub.GetSessionStats(planner_pb2.GetSessionStatsRequest(session_id="py-robot"), timeout=10)
        check("stats of the created session", stats.session_id == "py-robot" and stats.scans_integrated == 0, stats)

        sim_stub = simulator_pb2_grpc.SimulatorStub(sim_channel)
        code, details = code_of(sim_stub.Drive, simulator_pb2.DriveRequest(duration_s=0.0))
        check("Drive without a duration is INVALID_ARGUMENT",
              code == grpc.StatusCode.INVALID_ARGUMENT and "duration_s" in details, (code, details))

        with open(os.path.join(pki, "ca.pem"), "rb") as f:
            credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
        secure_stub = planner_pb2_grpc.PlannerStub(grpc.secure_channel(secure_address, credentials))
        created = secure_stub.CreateSession(planner_pb2.CreateSessionRequest(session_id="py-secure"), timeout=10,
                                            metadata=(("authorization", "Bearer " + TOKEN),))
        check("TLS with a token creates a session", created.session_id == "py-secure", created)
        request = planner_pb2.GetSessionStatsRequest(session_id="py-secure")
        try:
            secure_stub.GetSessionStats(request, timeout=10)
            code = grpc.StatusCode.OK
        except grpc.RpcError as error:
            code = error.code()
        check("without the token: UNAUTHENTICATED", code == grpc.StatusCode.UNAUTHENTICATED, code)
        try:
            secure_stub.GetSessionStats(request, timeout=10, metadata=(("authorization", "Bearer " + OTHER_TOKEN),))
            code = grpc.StatusCode.OK
        except grpc.RpcError as error:
            code = error.code()
        check("another principal's session: PERMISSION_DENIED", code == grpc.StatusCode.PERMISSION_DENIED, code)
    finally:
        for process in (planner, sim, secure):
            process.terminate()
        for label, process in (("planner", planner), ("sim", sim), ("secure planner", secure)):
            try:
                code = process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                code = None
            check(label + " exits 0 on SIGTERM", code == 0, code)

    print("%d passed, %d failed" % (passed, failed))
    if failed == 0:
        shutil.rmtree(work_dir, ignore_errors=True)
    else:
        print("the test files are kept in " + work_dir)
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
