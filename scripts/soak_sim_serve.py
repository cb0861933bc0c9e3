#!/usr/bin/env python3
"""Soak of `robosoccer sim --serve` (docs/robustness.md): a million hostile datagrams over
loopback to its four ports (blue and yellow RobotControl, SimulatorCommand, grSim) while it
serves a match, its resident memory sampled from /proc. Loopback only; bounded in count
and time; stops by itself.

    scripts/soak_sim_serve.py [--bin target/release/robosoccer] [--count 1000000] [--seed 1]

Each datagram is random bytes of a random length (0..1400), or a protobuf test vector
from crates/ssl/tests/vectors with random bytes flipped, cut short or extended.
Prints one line per sample (datagrams sent, RSS kB), then the server's report.
"""
import argparse, os, random, socket, subprocess, sys, time

ap = argparse.ArgumentParser()
ap.add_argument("--bin", default="target/release/robosoccer")
ap.add_argument("--count", type=int, default=1_000_000)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--base-port", type=int, default=41300)
args = ap.parse_args()

rng = random.Random(args.seed)
vectors_dir = os.path.join(os.path.dirname(__file__), "..", "crates", "ssl", "tests", "vectors")
vectors = [open(os.path.join(vectors_dir, f), "rb").read()
           for f in sorted(os.listdir(vectors_dir)) if f.endswith(".bin")]
p = args.base_port
ports = {"simulator": p, "blue": p + 1, "yellow": p + 2, "grsim": p + 3}
cmd = [args.bin, "sim", "--serve", "--seed", str(args.seed), "--duration", "100000",
       "--speed", "4",
       "--vision-to", f"127.0.0.1:{p + 10}", "--referee-to", f"127.0.0.1:{p + 11}",
       "--simulator-control", f"127.0.0.1:{ports['simulator']}",
       "--blue-control", f"127.0.0.1:{ports['blue']}",
       "--yellow-control", f"127.0.0.1:{ports['yellow']}",
       "--grsim", f"127.0.0.1:{ports['grsim']}"]
# Vision arrives here: the server still serving after the flood is checked on it.
vision = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
vision.bind(("127.0.0.1", p + 10))
server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
time.sleep(1.0)
if server.poll() is not None:
    print("server did not start:", server.stderr.read(), file=sys.stderr)
    sys.exit(2)


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def datagram():
    if rng.random() < 0.5:
        return bytes(rng.getrandbits(8) for _ in range(rng.randrange(0, 1400)))
    v = bytearray(rng.choice(vectors))
    for _ in range(rng.randrange(1, 8)):
        if v:
            v[rng.randrange(len(v))] = rng.getrandbits(8)
    r = rng.random()
    if r < 0.3:
        v = v[: rng.randrange(len(v) + 1)]
    elif r < 0.5:
        v += bytes(rng.getrandbits(8) for _ in range(rng.randrange(1, 64)))
    return bytes(v)


# A pool of datagrams reused in random order keeps Python's side fast.
pool = [datagram() for _ in range(4096)]
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
targets = [("127.0.0.1", port) for port in ports.values()]
samples = []
every = max(1, args.count // 20)
started = time.time()
for i in range(1, args.count + 1):
    try:
        sock.sendto(pool[rng.randrange(len(pool))], targets[i % 4])
    except OSError:
        pass  # a full buffer: the datagram is lost, as on a network
    if i % every == 0:
        if server.poll() is not None:
            print(f"server exited after {i} datagrams: {server.returncode}")
            print(server.stderr.read())
            sys.exit(1)
        samples.append((i, rss_kb(server.pid)))
        print(f"{i} datagrams sent, rss {samples[-1][1]} kB", flush=True)
    if time.time() - started > 1800:
        print("stopped after 30 minutes")
        break
vision.setblocking(False)
try:
    while True:
        vision.recv(65536)  # what queued up during the flood
except BlockingIOError:
    pass
vision.settimeout(2.0)
try:
    vision.recv(65536)
    print("still serving vision after the flood")
except socket.timeout:
    print("NO vision after the flood")
    server.kill()
    sys.exit(1)
server.terminate()
out, err = server.communicate(timeout=30)
print("server report:", out.strip()[-2000:], err.strip()[-2000:])
warm = [kb for _, kb in samples[len(samples) // 4:]]
if warm:
    print(f"rss after warm-up: min {min(warm)} kB, max {max(warm)} kB, growth {100.0 * (max(warm) - min(warm)) / min(warm):.1f} %")
